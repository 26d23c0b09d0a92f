#pragma once
// The project's version (CMakeLists.txt's project(VERSION)), written into every output
// that says what made it: records, summaries, decks, --version.
namespace addedmass::core {

const char* project_version();

}  // namespace addedmass::core
