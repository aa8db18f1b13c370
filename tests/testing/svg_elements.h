// What a chart test checks of an SVG file, read by a real XML parser.
#ifndef ROBOEMU_TESTS_TESTING_SVG_ELEMENTS_H_
#define ROBOEMU_TESTS_TESTING_SVG_ELEMENTS_H_

#include <string>
#include <vector>

#include "tests/testing/temp_dir.h"

namespace roboemu::testing {

// Parses the SVG file at `svg_path` with Python's ElementTree and returns
// one line "<tag> <class> <title>" ("-" for no title) per element whose
// class is one of `classes` (no commas in them), in document order;
// "ERROR ..." when it does not parse or the root is not an <svg> element.
// Scratch files go to `dir`.
std::vector<std::string> SvgElements(const TempDir& dir,
                                     const std::string& svg_path,
                                     const std::vector<std::string>& classes = {
                                         "median", "band", "point"});

// The titles of the <tag class="cls"> elements of the SVG file at
// `svg_path`, in document order; the "ERROR ..." line of SvgElements when
// it does not parse or is not SVG.
std::vector<std::string> SvgTitles(const TempDir& dir,
                                   const std::string& svg_path,
                                   const std::string& tag,
                                   const std::string& cls);

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_SVG_ELEMENTS_H_
