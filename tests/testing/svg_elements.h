// What a chart test checks of an SVG file, read by a real XML parser.
#ifndef ROBOEMU_TESTS_TESTING_SVG_ELEMENTS_H_
#define ROBOEMU_TESTS_TESTING_SVG_ELEMENTS_H_

#include <string>
#include <vector>

#include "tests/testing/temp_dir.h"

namespace roboemu::testing {

// Parses the SVG file at `svg_path` with Python's ElementTree and returns
// one line "<tag> <class> <title>" per element whose class is median, band
// or point, in document order; "ERROR ..." when it does not parse or the
// root is not an <svg> element. Scratch files go to `dir`.
std::vector<std::string> SvgElements(const TempDir& dir,
                                     const std::string& svg_path);

}  // namespace roboemu::testing

#endif  // ROBOEMU_TESTS_TESTING_SVG_ELEMENTS_H_
