#include "client/file_io.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "absl/strings/str_cat.h"

namespace roboemu::client {

absl::StatusOr<std::string> ReadInput(const std::string& path) {
  if (path == "-") {
    std::ostringstream s;
    s << std::cin.rdbuf();
    return s.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::NotFoundError(
        absl::StrCat("--input: cannot open \"", path, "\""));
  }
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

absl::Status WriteOutput(const std::string& path, absl::string_view contents) {
  if (path == "-") {
    std::cout.write(contents.data(), contents.size());
    std::cout.flush();
    if (!std::cout) return absl::UnavailableError("cannot write to stdout");
    return absl::OkStatus();
  }
  const std::string tmp = absl::StrCat(path, ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return absl::NotFoundError(
          absl::StrCat("--output: cannot create \"", tmp, "\""));
    }
    out.write(contents.data(), contents.size());
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      return absl::DataLossError(absl::StrCat("cannot write \"", tmp, "\""));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return absl::NotFoundError(
        absl::StrCat("--output: cannot rename to \"", path, "\""));
  }
  return absl::OkStatus();
}

}  // namespace roboemu::client
