#pragma once
/// @file
/// SHA-256 (FIPS 180-4) of a byte string, used to identify the hand and object files a plan
/// was made for.

#include <string>
#include <string_view>

namespace vsg::model {

/// Lowercase hexadecimal SHA-256 digest (64 characters) of `bytes`.
std::string Sha256Hex(std::string_view bytes);

}  // namespace vsg::model
