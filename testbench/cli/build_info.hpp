// What was built, from what, with what: recorded in every run's manifest and by --version.
#pragma once

namespace we::cli {

struct BuildInfo {
  const char* version;
  const char* git_revision;
  const char* systemc_version;
  const char* compiler;
  const char* cxx_standard;
  const char* build_type;
};

const BuildInfo& build_info();  // defined in the generated build_info.cpp

}  // namespace we::cli
