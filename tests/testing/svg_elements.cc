#include "tests/testing/svg_elements.h"

#include <sys/wait.h>

#include <cstdlib>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"

namespace roboemu::testing {

std::vector<std::string> SvgElements(const TempDir& dir,
                                     const std::string& svg_path,
                                     const std::vector<std::string>& classes) {
  const std::string script = dir.File("check_svg.py");
  const std::string out = dir.File("check_svg.out");
  WriteFile(
      script,
      "import sys, xml.etree.ElementTree as E\n"
      "ns = '{http://www.w3.org/2000/svg}'\n"
      "classes = sys.argv[2].split(',')\n"
      "try:\n"
      "    root = E.parse(sys.argv[1]).getroot()\n"
      "except Exception as e:\n"
      "    print('ERROR', e); sys.exit(0)\n"
      "if root.tag != ns + 'svg':\n"
      "    print('ERROR root', root.tag); sys.exit(0)\n"
      "for e in root.iter():\n"
      "    c = e.get('class')\n"
      "    if c in classes:\n"
      "        t = e.find(ns + 'title')\n"
      "        print(e.tag[len(ns):], c, t.text if t is not None else '-')\n");
  const std::string command =
      absl::StrCat("/usr/bin/python3 ", script, " ", svg_path, " ",
                   absl::StrJoin(classes, ","), " > ", out);
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  std::vector<std::string> lines =
      absl::StrSplit(ReadFile(out), '\n', absl::SkipEmpty());
  return lines;
}

std::vector<std::string> SvgTitles(const TempDir& dir,
                                   const std::string& svg_path,
                                   const std::string& tag,
                                   const std::string& cls) {
  const std::string prefix = absl::StrCat(tag, " ", cls, " ");
  std::vector<std::string> titles;
  for (const std::string& line : SvgElements(dir, svg_path, {cls})) {
    if (absl::StartsWith(line, "ERROR")) return {line};
    if (absl::StartsWith(line, prefix))
      titles.push_back(line.substr(prefix.size()));
  }
  return titles;
}

}  // namespace roboemu::testing
