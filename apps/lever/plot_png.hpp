// A still picture of an HTML page, taken by headless Chromium (Debian's `chromium`, or the
// program $LEVER_CHROMIUM names): for `--png`, where a report wants an image, not a page.
#pragma once
#include <string>

namespace lever::cli {

// Renders `html` in a window of width x height CSS pixels and writes the screenshot to
// `png_path` atomically. Throws InputError when no Chromium runs or it writes no picture.
void write_page_png(const std::string& html, double width, double height, const std::string& png_path);

// The Chromium program: $LEVER_CHROMIUM when set, else the first of chromium, chromium-browser
// on PATH; "" when there is none.
std::string chromium_program();

}  // namespace lever::cli
