// Deterministic mutation driver for LLVMFuzzerTestOneInput, for compilers without libFuzzer (GCC).
// Runs every seed as is, then mutated copies (bit flips, byte sets, inserts, deletes, duplications, splices
// and dictionary tokens) from a fixed-seed PRNG until the iteration or time budget is spent.
//
//   canlog_fuzz_driver [--iterations N] [--seconds S] [--seed N] [--max-length N] <file or directory>...

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

struct Options {
  std::uint64_t iterations = 100000;
  double seconds = 15.0;
  std::uint32_t seed = 1;
  std::size_t max_length = 12000;
  std::vector<std::string> inputs;
};

// Fragments of the candump grammar, so mutations reach the deeper parser states quickly.
const std::vector<std::string>& dictionary() {
  static const std::vector<std::string> tokens = {
      "(",      ")",         ".",    "#",         "##",
      "#R",     "#r",        " R",   " T",        "\n",
      "\r\n",   " ",         "\t",   "vcan0",     "1700000000.123456",
      "000000", "000000000", "123#", "1FFFFFFF#", "20000080#",
      "7FF##1", "##3",       "R8",   "DEADBEEF",  "0011223344556677"};
  return tokens;
}

bool parse_options(int argc, char** argv, Options& options) {
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    const bool has_value = i + 1 < argc;
    if (argument == "--iterations" && has_value) {
      options.iterations = std::strtoull(argv[++i], nullptr, 10);
    } else if (argument == "--seconds" && has_value) {
      options.seconds = std::strtod(argv[++i], nullptr);
    } else if (argument == "--seed" && has_value) {
      options.seed = static_cast<std::uint32_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (argument == "--max-length" && has_value) {
      options.max_length = std::strtoull(argv[++i], nullptr, 10);
    } else if (argument.rfind("--", 0) == 0) {
      return false;
    } else {
      options.inputs.push_back(argument);
    }
  }
  return !options.inputs.empty();
}

Bytes read_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

// Directory entries are sorted so that the run is the same on every file system.
std::vector<Bytes> load_seeds(const std::vector<std::string>& inputs) {
  std::vector<std::filesystem::path> files;
  for (const std::string& input : inputs) {
    if (std::filesystem::is_directory(input)) {
      for (const auto& entry : std::filesystem::directory_iterator(input)) {
        if (entry.is_regular_file()) {
          files.push_back(entry.path());
        }
      }
    } else {
      files.emplace_back(input);
    }
  }
  std::sort(files.begin(), files.end());
  std::vector<Bytes> seeds;
  for (const auto& file : files) {
    seeds.push_back(read_file(file));
  }
  return seeds;
}

class Mutator {
 public:
  Mutator(std::uint32_t seed, const std::vector<Bytes>& seeds, std::size_t max_length)
      : random_(seed), seeds_(seeds), max_length_(max_length) {}

  Bytes next() {
    Bytes input = seeds_[below(seeds_.size())];
    const std::size_t rounds = 1U + below(8);
    for (std::size_t i = 0; i < rounds; ++i) {
      mutate(input);
    }
    if (input.size() > max_length_) {
      input.resize(max_length_);
    }
    return input;
  }

 private:
  std::size_t below(std::size_t bound) {
    return bound == 0U ? 0U : std::uniform_int_distribution<std::size_t>(0, bound - 1U)(random_);
  }

  void mutate(Bytes& input) {
    const std::size_t position = below(input.size() + 1U);
    switch (below(7)) {
      case 0:
        if (position < input.size()) {
          input[position] = static_cast<std::uint8_t>(input[position] ^ (1U << below(8)));
        }
        break;
      case 1:
        if (position < input.size()) {
          input[position] = static_cast<std::uint8_t>(below(256));
        }
        break;
      case 2:
        input.insert(input.begin() + static_cast<std::ptrdiff_t>(position),
                     static_cast<std::uint8_t>(below(256)));
        break;
      case 3: {
        const std::size_t count = std::min(input.size() - std::min(position, input.size()), 1U + below(16));
        const auto first = input.begin() + static_cast<std::ptrdiff_t>(position);
        input.erase(first, first + static_cast<std::ptrdiff_t>(count));
        break;
      }
      case 4: {
        // Repeat a slice: makes long lines and lines crossing the reader's chunk boundaries.
        const std::size_t count = std::min(input.size() - std::min(position, input.size()), 1U + below(64));
        const Bytes slice(input.begin() + static_cast<std::ptrdiff_t>(position),
                          input.begin() + static_cast<std::ptrdiff_t>(position + count));
        const std::size_t copies = 1U + below(64);
        for (std::size_t i = 0; i < copies && input.size() < max_length_; ++i) {
          input.insert(input.begin() + static_cast<std::ptrdiff_t>(position), slice.begin(), slice.end());
        }
        break;
      }
      case 5: {
        const Bytes& other = seeds_[below(seeds_.size())];
        const std::size_t from = below(other.size() + 1U);
        input.resize(position);
        input.insert(input.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
      default: {
        const std::string& token = dictionary()[below(dictionary().size())];
        input.insert(input.begin() + static_cast<std::ptrdiff_t>(position), token.begin(), token.end());
        break;
      }
    }
  }

  std::mt19937 random_;
  const std::vector<Bytes>& seeds_;
  std::size_t max_length_;
};

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse_options(argc, argv, options)) {
    std::fprintf(
        stderr,
        "usage: %s [--iterations N] [--seconds S] [--seed N] [--max-length N] <file or directory>...\n",
        argv[0]);
    return 2;
  }
  const std::vector<Bytes> seeds = load_seeds(options.inputs);
  if (seeds.empty()) {
    std::fprintf(stderr, "no seed files found\n");
    return 2;
  }
  for (const Bytes& seed : seeds) {
    LLVMFuzzerTestOneInput(seed.data(), seed.size());
  }
  Mutator mutator(options.seed, seeds, options.max_length);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t done = 0;
  std::uint64_t total_bytes = 0;
  for (; done < options.iterations; ++done) {
    if ((done % 256U) == 0U &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= options.seconds) {
      break;
    }
    const Bytes input = mutator.next();
    total_bytes += input.size();
    LLVMFuzzerTestOneInput(input.data(), input.size());
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%zu seeds, %llu mutated inputs (%llu bytes) in %.1f s, seed %u: no invariant violated\n",
              seeds.size(), static_cast<unsigned long long>(done),
              static_cast<unsigned long long>(total_bytes), elapsed, options.seed);
  return 0;
}
