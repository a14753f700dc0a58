#pragma once
// An export that cannot be done with what the session holds (no such poses yet, no grid map,
// a scan without a pose). File problems stay io::IoError.
#include <stdexcept>

namespace mapstation::pipeline {

class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mapstation::pipeline
