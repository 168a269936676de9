// Names that reach files, scripts, dictionaries and web pages: what they may contain. A vehicle
// name appears in OpenFOAM scripts' comments, reports and database records; a part name becomes
// an STL solid, an OpenFOAM patch and a dictionary key. Anything else is refused where it is read,
// so no name can carry a shell command, a dictionary directive or markup.
#pragma once

#include <string>
#include <string_view>

namespace manta {

/// 1–120 characters: letters, digits, space and _ - . , ( ) + : / #; no leading or trailing space.
bool isVehicleName(std::string_view name);
inline constexpr const char* kVehicleNameRule =
    "1-120 characters of letters, digits, space and _ - . , ( ) + : / # (no leading or trailing space)";

/// 1–64 characters: a letter, then letters, digits and _ (an OpenFOAM word and STL solid name).
bool isPartName(std::string_view name);
inline constexpr const char* kPartNameRule = "a letter, then letters, digits and _ (at most 64 characters)";

/// Text for XML, SVG or HTML content and attribute values: & < > " ' as character references.
std::string escapeMarkup(std::string_view text);

}  // namespace manta
