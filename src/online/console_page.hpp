#pragma once
// The console's page (src/online/console_page.html), compiled into the
// library by CMake (cmake/console_page.cmake) so that it needs no file and
// no network at run time.
#include <string_view>

namespace midhmi::online {

/// The page's HTML, with its script and style inline.
std::string_view console_page() noexcept;

}  // namespace midhmi::online
