#include "dropd/core/regular_file.h"

#include <fstream>
#include <system_error>

#include "dropd/core/errors.h"

namespace dropd {

std::uintmax_t CheckRegularFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError(path.string(), "file not found");
  if (std::filesystem::is_directory(status)) {
    throw InputError(path.string(), "is a folder, expected a file");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(path.string(),
                     "is not a regular file (a device, pipe or socket cannot be read as input)");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path.string(), "cannot read the file size: " + ec.message());
  if (size > max_bytes) {
    throw InputError(path.string(), "is " + std::to_string(size) + " bytes, more than the " +
                                        std::to_string(max_bytes) +
                                        " allowed for this kind of input file");
  }
  return size;
}

std::string ReadRegularFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const std::uintmax_t size = CheckRegularFile(path, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file for reading");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError(path.string(), "read error");
  return text;
}

}  // namespace dropd
