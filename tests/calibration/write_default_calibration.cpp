// Writes dump_calibration(Calibration<double>{}) to the given path: the way to regenerate
// firmware/calibration/c_class_default.json after a deliberate change of the compiled-in defaults.

#include <cstdio>
#include <string>

#include "hal/calibration_json.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output.json>\n", argv[0]);
    return 2;
  }
  const std::string text = mu::hal::dump_calibration(mu::est::Calibration<double>{});
  std::FILE* file = std::fopen(argv[1], "wb");
  if (file == nullptr) {
    std::perror(argv[1]);
    return 1;
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::perror(argv[1]);
    return 1;
  }
  return 0;
}
