#pragma once
// One check for "this reader fails clearly": the action throws io::IoError whose file is `file`,
// whose message names the file and contains `problem`, and whose location matches `location`
// (exactly, or as a prefix such as "byte" when the offset itself is not the point).
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "mapstation/io/error.hpp"

namespace mapstation::test {

enum class LocationMatch { Exact, Prefix };

inline void expectIoErrorWhere(const std::function<void()>& action, const std::filesystem::path& file,
                               const std::string& problem, const std::string& location, LocationMatch match) {
  try {
    action();
    ADD_FAILURE() << "expected an IoError for " << file;
  } catch (const io::IoError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file.string()) << what;
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << "message: " << what << "\nexpected to contain: " << problem;
    if (match == LocationMatch::Exact) {
      EXPECT_EQ(e.location(), location) << what;
    } else {
      EXPECT_EQ(e.location().rfind(location, 0), 0u) << "location '" << e.location() << "' in " << what;
    }
    if (!location.empty()) {
      EXPECT_NE(what.find(location), std::string::npos) << what;
    }
  }
}

}  // namespace mapstation::test
