// Keeps the io library non-empty until its readers land.
