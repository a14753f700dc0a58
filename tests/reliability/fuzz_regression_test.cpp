// Replays every crash reproducer kept under tests/data/fuzz/<target>/ through the same entry the
// fuzzer used: each must now be rejected with io::IoError (naming the file), never crash or throw
// anything else. Under the sanitizer build a regression is also an ASan/UBSan report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz_targets.hpp"
#include "mapstation/io/error.hpp"
#include "test_data.hpp"

namespace mapstation::fuzz {
namespace {

namespace fs = std::filesystem;

std::string bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzRegressions, EveryFolderNamesATarget) {
  const fs::path root = test::testDataFile("fuzz");
  ASSERT_TRUE(fs::is_directory(root)) << root;
  for (const auto& entry : fs::directory_iterator(root)) {
    if (!entry.is_directory()) continue;
    EXPECT_NE(findTarget(entry.path().filename().string()), nullptr)
        << entry.path() << " is not a fuzz target (see targets() in fuzz_targets.cpp)";
  }
}

TEST(FuzzRegressions, EveryReproducerIsRejectedWithIoError) {
  const fs::path root = test::testDataFile("fuzz");
  std::size_t replayed = 0;
  for (const Target& target : targets()) {
    const fs::path folder = root / target.name;
    if (!fs::is_directory(folder)) continue;
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (!entry.is_regular_file()) continue;
      const std::string bytes = bytesOf(entry.path());
      SCOPED_TRACE(entry.path().string());
      try {
        target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        ADD_FAILURE() << "accepted; a reproducer must be a bad input";
      } catch (const io::IoError& e) {
        EXPECT_FALSE(e.problem().empty());
      } catch (const std::exception& e) {
        ADD_FAILURE() << "threw something other than IoError: " << e.what();
      }
      ++replayed;
    }
  }
  std::cout << "replayed " << replayed << " fuzz reproducers\n";
  EXPECT_GT(replayed, 0u);
}

TEST(FuzzRegressions, PartsAreSplitAtTheSeparator) {
  const std::string input = std::string("yaml") + std::string(kPartSeparator) + "image";
  const auto* data = reinterpret_cast<const std::uint8_t*>(input.data());
  EXPECT_EQ(splitParts(data, input.size(), 2), (std::vector<std::string>{"yaml", "image"}));
  EXPECT_EQ(splitParts(data, input.size(), 3), (std::vector<std::string>{"yaml", "image", ""}));
  EXPECT_EQ(splitParts(data, input.size(), 1), (std::vector<std::string>{input}));
}

}  // namespace
}  // namespace mapstation::fuzz
