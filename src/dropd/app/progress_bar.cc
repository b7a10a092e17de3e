#include "dropd/app/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace dropd::app {
namespace {
constexpr int kBarWidth = 30;
constexpr double kRedrawSeconds = 0.2;
}  // namespace

ProgressBar::ProgressBar(std::string label, double quiet_seconds)
    : label_(std::move(label)), quiet_seconds_(quiet_seconds), tty_(isatty(STDERR_FILENO) != 0) {}

ProgressBar::~ProgressBar() { Finish(); }

void ProgressBar::Update(std::size_t done, std::optional<std::size_t> total) {
  const double elapsed = timer_.ElapsedSeconds();
  if (elapsed < quiet_seconds_) return;
  const double fps = elapsed > 0 ? done / elapsed : 0.0;
  const double fraction = total && *total > 0 ? static_cast<double>(done) / *total : 0.0;
  if (!tty_) {
    const int decile = static_cast<int>(fraction * 10);
    if (!total || decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %zu/%zu frames (%.1f fps)\n", label_.c_str(), done, *total, fps);
    return;
  }
  if (elapsed - last_draw_s_ < kRedrawSeconds && (!total || done < *total)) return;
  last_draw_s_ = elapsed;
  drawn_ = true;
  if (total) {
    const int filled = static_cast<int>(fraction * kBarWidth);
    const std::string bar = std::string(filled, '#') + std::string(kBarWidth - filled, '.');
    const double eta = fps > 0 ? (*total - done) / fps : 0.0;
    std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.1f fps  ETA %.0fs ", label_.c_str(), bar.c_str(), done,
                 *total, fps, eta);
  } else {
    std::fprintf(stderr, "\r%s %zu frames  %.1f fps ", label_.c_str(), done, fps);
  }
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace dropd::app
