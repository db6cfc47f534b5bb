// Reading and writing logs must not touch the heap. This executable replaces the global allocation functions
// with counting ones (docs/background.md 5.2 pattern) and counts only inside the measured window.

#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <string>

#include "hal/byte_stream.hpp"
#include "hal/candump_log.hpp"

namespace {

bool g_counting = false;
std::size_t g_allocations = 0;

void* counted_allocate(std::size_t size) {
  if (g_counting) {
    ++g_allocations;
  }
  void* memory = std::malloc(size == 0U ? 1U : size);
  if (memory == nullptr) {
    throw std::bad_alloc();
  }
  return memory;
}

class AllocationWindow {
 public:
  AllocationWindow() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationWindow() { g_counting = false; }
  AllocationWindow(const AllocationWindow&) = delete;
  AllocationWindow& operator=(const AllocationWindow&) = delete;
};

// A preallocated sink: the writer side of the test must not allocate either.
class FixedSink final : public mu::hal::ByteSink {
 public:
  explicit FixedSink(std::string& storage) : storage_(storage) {}
  bool write(const char* data, std::size_t length) override {
    if (length > storage_.size() - used_) {
      return false;
    }
    storage_.replace(used_, length, data, length);
    used_ += length;
    return true;
  }
  std::size_t used() const { return used_; }

 private:
  std::string& storage_;
  std::size_t used_ = 0;
};

class CountingDiagnostics final : public mu::canlog::DiagnosticSink {
 public:
  void report(const mu::canlog::Diagnostic&) override { ++reports; }
  std::size_t reports = 0;
};

std::string ten_thousand_lines() {
  std::string text;
  for (int i = 0; i < 10000; ++i) {
    switch (i % 5) {
      case 0:
        text += "(1700000000." + std::to_string(100000 + i) + ") can0 123#DEADBEEF\n";
        break;
      case 1:
        text += "(1700000001.000000) vcan12 1FFFFFFF##3" + std::string(128, 'A') + " R\r\n";
        break;
      case 2:
        text += "# comment\n";
        break;
      case 3:
        text += "(1700000000.000000) can0 123#XYZ\n";  // malformed, backwards timestamps around it
        break;
      default:
        text += "(1700000002.000000) can0 7FF#R8\n";
        break;
    }
  }
  return text;
}

TEST(canlog, AllocationCounterSeesAllocations) {
  std::size_t seen = 0;
  {
    AllocationWindow window;
    delete new int(1);
    seen = g_allocations;
  }
  EXPECT_EQ(seen, 1U);
}

TEST(canlog, ReadingAndWritingTenThousandLinesAllocatesNothing) {
  const std::string text = ten_thousand_lines();
  std::string output(text.size(), '\0');
  FixedSink sink(output);
  mu::hal::MemoryByteSource source(text.data(), text.size());
  CountingDiagnostics diagnostics;
  mu::canlog::LogReader reader(source, mu::canlog::Strictness::kSkipMalformed, &diagnostics);
  mu::canlog::LogWriter writer(sink);
  mu::canlog::LogRecord record{};
  std::size_t allocations = 0;
  bool all_written = true;
  {
    AllocationWindow window;
    while (reader.next(record) == mu::canlog::LogReader::Status::kRecord) {
      all_written = writer.write(record) && all_written;
    }
    allocations = g_allocations;
  }
  EXPECT_EQ(allocations, 0U);
  EXPECT_TRUE(all_written);
  EXPECT_EQ(reader.line_number(), 10000U);
  EXPECT_EQ(reader.records(), 6000U);
  EXPECT_EQ(reader.malformed_lines(), 2000U);
  EXPECT_EQ(diagnostics.reports, reader.malformed_lines() + reader.backwards_timestamps());
  EXPECT_GT(reader.backwards_timestamps(), 0U);
  EXPECT_EQ(writer.records(), 6000U);
}

}  // namespace

void* operator new(std::size_t size) { return counted_allocate(size); }
void* operator new[](std::size_t size) { return counted_allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete[](void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }
void operator delete[](void* memory, std::size_t) noexcept { std::free(memory); }
