#pragma once
// Headless Chromium (Debian's `chromium`) for the reports' browser tests: finding it and running
// it on a page with a screenshot or a DOM dump.

#include <cstdlib>
#include <filesystem>
#include <string>

namespace vsg::reports::test {

/// $VSG_CHROMIUM, else /usr/bin/chromium or /usr/bin/chromium-browser; "" when absent.
inline std::string FindChromium() {
  if (const char* env = std::getenv("VSG_CHROMIUM"); env != nullptr && *env != '\0') return env;
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (std::filesystem::exists(candidate)) return candidate;
  }
  return "";
}

/// The flags of the old headless mode without a GPU (the SVG report).
inline constexpr const char* kChromiumNoGpu = "--headless --disable-gpu";
/// The new headless mode with software WebGL (SwiftShader), for three.js pages.
inline constexpr const char* kChromiumSoftwareGl =
    "--headless=new --use-gl=swiftshader --enable-unsafe-swiftshader";

/// Runs chromium with `flags` and `mode` ("--screenshot=FILE" or "--dump-dom") on `url` (a
/// file:// URL, quoted here), in the profile folder `profile`, output to `stdout_file` and
/// `stderr_file`; returns the exit status.
inline int RunChromium(const std::string& chromium, const std::string& flags,
                       const std::filesystem::path& profile, const std::string& mode,
                       const std::string& url, const std::filesystem::path& stdout_file,
                       const std::filesystem::path& stderr_file,
                       const std::string& window = "1400,1000") {
  const std::string cmd = "timeout 120 '" + chromium + "' " + flags +
                          " --no-sandbox --hide-scrollbars --no-first-run "
                          "--no-default-browser-check --user-data-dir='" +
                          profile.string() + "' --window-size=" + window + " " + mode + " '" + url +
                          "' > '" + stdout_file.string() + "' 2> '" + stderr_file.string() + "'";
  return std::system(cmd.c_str());
}

}  // namespace vsg::reports::test
