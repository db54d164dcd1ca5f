#pragma once
namespace dmhs {
inline constexpr const char* kVersion = "0.1.0";
}
