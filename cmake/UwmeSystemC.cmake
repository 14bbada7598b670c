# Finds SystemC and defines the target uwme::systemc (an INTERFACE target that
# links the SystemC library found; TLM-2.0 headers come with it).
#
# Where SystemC comes from, first match wins (docs/building.md):
#   1. SYSTEMC_HOME (cache variable, else the environment): an installation made by
#      Accellera's CMake (find_package(SystemCLanguage CONFIG)) or by its autotools
#      (pkg-config files below SYSTEMC_HOME). Set but unusable is an error.
#   2. UWME_SYSTEMC_PREFIX: the install that scripts/build_systemc.sh made in the
#      project's cache. The scripts pass it with -D; when it is not given, the
#      script itself is asked (`build_systemc.sh --print-prefix`), so the cache
#      path is computed in one place only (scripts/lib/common.sh).
#   3. pkg-config `systemc` + `tlm`: Debian's libsystemc-dev.
# UWME_SYSTEMC=debian skips 1 and 2 and takes Debian's package.
#
# The C++ standard must be the one SystemC was built with: its headers create a
# static object whose constructor is named after version and standard
# (sc_api_version_2_3_4_cxx201703L), so a mismatch only shows when linking. The
# check below links a tiny program at configure time to say so early and clearly.
include_guard(GLOBAL)

set(UWME_SYSTEMC "auto" CACHE STRING
    "Which SystemC to use: auto (SYSTEMC_HOME, then the cache install, then pkg-config) or debian (pkg-config only)")
set_property(CACHE UWME_SYSTEMC PROPERTY STRINGS auto debian)
set(SYSTEMC_HOME "" CACHE PATH
    "A SystemC installation to use (empty: the SYSTEMC_HOME environment variable, if set)")
set(UWME_SYSTEMC_PREFIX "" CACHE PATH
    "SystemC installed by scripts/build_systemc.sh (empty: ask 'build_systemc.sh --print-prefix')")

if(NOT UWME_SYSTEMC MATCHES "^(auto|debian)$")
  message(FATAL_ERROR "UWME_SYSTEMC='${UWME_SYSTEMC}' is not understood: use 'auto' or 'debian'.")
endif()

set(_uwme_sc_target "")     # the target uwme::systemc will link
set(_uwme_sc_where "")      # what to print

# Tries an Accellera CMake install below ROOT; sets _uwme_sc_target on success.
macro(_uwme_systemc_try_config root)
  # A config found under another root in an earlier configure run must not stick.
  if(SystemCLanguage_DIR)
    string(FIND "${SystemCLanguage_DIR}/" "${root}/" _uwme_pos)
    if(NOT _uwme_pos EQUAL 0)
      unset(SystemCLanguage_DIR CACHE)
    endif()
  endif()
  find_package(SystemCLanguage CONFIG QUIET PATHS "${root}" NO_DEFAULT_PATH)
  if(SystemCLanguage_FOUND AND TARGET SystemC::systemc)
    if(DEFINED SystemC_CXX_STANDARD AND NOT "${SystemC_CXX_STANDARD}" STREQUAL "${CMAKE_CXX_STANDARD}")
      message(FATAL_ERROR
        "SystemC at ${root} was built for C++${SystemC_CXX_STANDARD}, this project builds C++${CMAKE_CXX_STANDARD}; "
        "the link would fail on sc_api_version_..._cxx.... Use a SystemC built with "
        "-DCMAKE_CXX_STANDARD=${CMAKE_CXX_STANDARD} (scripts/build_systemc.sh builds C++17 ones).")
    endif()
    set(_uwme_sc_target SystemC::systemc)
    set(_uwme_sc_where "Accellera CMake package ${SystemCLanguage_VERSION} in ${root}")
  endif()
endmacro()

# Tries pkg-config systemc + tlm (optionally below ROOT); sets _uwme_sc_target.
macro(_uwme_systemc_try_pkgconfig root)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    set(_uwme_saved_pcpath "$ENV{PKG_CONFIG_PATH}")
    if(NOT "${root}" STREQUAL "")
      file(GLOB _uwme_pcdirs LIST_DIRECTORIES true "${root}/lib*/pkgconfig" "${root}/lib/*/pkgconfig")
      string(REPLACE ";" ":" _uwme_pcdirs "${_uwme_pcdirs}")
      set(ENV{PKG_CONFIG_PATH} "${_uwme_pcdirs}:$ENV{PKG_CONFIG_PATH}")
    endif()
    # The result variables are cached by pkg_check_modules; forget a previous answer.
    unset(UWME_PC_SYSTEMC_FOUND CACHE)
    pkg_check_modules(UWME_PC_SYSTEMC QUIET IMPORTED_TARGET GLOBAL systemc tlm)
    set(ENV{PKG_CONFIG_PATH} "${_uwme_saved_pcpath}")
    if(UWME_PC_SYSTEMC_FOUND AND NOT "${root}" STREQUAL "")
      # Below ROOT only: a system-wide systemc.pc must not stand in for SYSTEMC_HOME.
      string(FIND "${UWME_PC_SYSTEMC_systemc_PREFIX}/" "${root}/" _uwme_pos)
      if(NOT _uwme_pos EQUAL 0)
        set(UWME_PC_SYSTEMC_FOUND FALSE)
      endif()
    endif()
    if(UWME_PC_SYSTEMC_FOUND)
      set(_uwme_sc_target PkgConfig::UWME_PC_SYSTEMC)
      set(_uwme_sc_where "pkg-config systemc ${UWME_PC_SYSTEMC_systemc_VERSION} + tlm (${UWME_PC_SYSTEMC_systemc_PREFIX})")
    endif()
  endif()
endmacro()

if(UWME_SYSTEMC STREQUAL "auto")
  # 1. SYSTEMC_HOME
  set(_uwme_sc_home "${SYSTEMC_HOME}")
  if(_uwme_sc_home STREQUAL "" AND DEFINED ENV{SYSTEMC_HOME})
    set(_uwme_sc_home "$ENV{SYSTEMC_HOME}")
  endif()
  if(NOT _uwme_sc_home STREQUAL "")
    get_filename_component(_uwme_sc_home "${_uwme_sc_home}" ABSOLUTE)
    _uwme_systemc_try_config("${_uwme_sc_home}")
    if(NOT _uwme_sc_target)
      _uwme_systemc_try_pkgconfig("${_uwme_sc_home}")
    endif()
    if(NOT _uwme_sc_target)
      message(FATAL_ERROR
        "SYSTEMC_HOME=${_uwme_sc_home} holds no usable SystemC: found neither "
        "lib/cmake/SystemCLanguage/SystemCLanguageConfig.cmake nor lib*/pkgconfig/systemc.pc there. "
        "Fix or unset SYSTEMC_HOME (then scripts/build_systemc.sh builds one, or UWME_SYSTEMC=debian uses Debian's).")
    endif()
    set(_uwme_sc_where "SYSTEMC_HOME: ${_uwme_sc_where}")
  endif()

  # 2. the cache install of scripts/build_systemc.sh
  if(NOT _uwme_sc_target)
    set(_uwme_sc_prefix "${UWME_SYSTEMC_PREFIX}")
    if(_uwme_sc_prefix STREQUAL "")
      find_program(UWME_BASH bash)
      mark_as_advanced(UWME_BASH)
      if(UWME_BASH)
        execute_process(
          COMMAND "${UWME_BASH}" "${PROJECT_SOURCE_DIR}/scripts/build_systemc.sh" --print-prefix
          OUTPUT_VARIABLE _uwme_sc_prefix
          RESULT_VARIABLE _uwme_rc
          ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
        if(NOT _uwme_rc EQUAL 0)
          set(_uwme_sc_prefix "")
        endif()
      endif()
    elseif(NOT EXISTS "${_uwme_sc_prefix}/lib/cmake/SystemCLanguage/SystemCLanguageConfig.cmake")
      message(FATAL_ERROR
        "UWME_SYSTEMC_PREFIX=${_uwme_sc_prefix} holds no SystemC CMake package "
        "(lib/cmake/SystemCLanguage/SystemCLanguageConfig.cmake); run scripts/build_systemc.sh, "
        "which prints the prefix to pass.")
    endif()
    if(NOT _uwme_sc_prefix STREQUAL "")
      _uwme_systemc_try_config("${_uwme_sc_prefix}")
      if(_uwme_sc_target)
        set(_uwme_sc_where "cache install: ${_uwme_sc_where}")
      endif()
    endif()
  endif()
endif()

# 3. pkg-config (Debian's libsystemc-dev)
if(NOT _uwme_sc_target)
  _uwme_systemc_try_pkgconfig("")
  if(_uwme_sc_target)
    set(_uwme_sc_where "Debian/system: ${_uwme_sc_where}")
  endif()
endif()

if(NOT _uwme_sc_target)
  message(FATAL_ERROR
    "SystemC not found. Choose one of:\n"
    "  1. SYSTEMC_HOME=<install>       an existing SystemC installation (env or -DSYSTEMC_HOME=)\n"
    "  2. scripts/build_systemc.sh     builds Accellera's release into the project cache; pass the\n"
    "                                  prefix it prints as -DUWME_SYSTEMC_PREFIX= (scripts/test.sh does)\n"
    "  3. apt-get install libsystemc-dev, then -DUWME_SYSTEMC=debian (pkg-config systemc + tlm)\n"
    "Or configure with -DUWME_WITH_SYSTEMC=OFF to build without the SystemC views.")
endif()

# Link check: catches a SystemC built for another C++ standard (or a broken one)
# now rather than at the first SystemC executable. The cached result is keyed on
# the provider, so choosing another SystemC checks again.
include(CheckCXXSourceCompiles)
string(MAKE_C_IDENTIFIER "${_uwme_sc_where}" _uwme_sc_key)
string(MD5 _uwme_sc_key "${_uwme_sc_key}${CMAKE_CXX_COMPILER}${CMAKE_CXX_STANDARD}")
set(CMAKE_REQUIRED_LIBRARIES ${_uwme_sc_target})
set(CMAKE_REQUIRED_QUIET ON)
check_cxx_source_compiles([[
#include <systemc>
#include <tlm>
int sc_main(int, char**) { return 0; }
int main() { return sc_core::sc_version() != nullptr ? 0 : 1; }
]] UWME_SYSTEMC_LINKS_${_uwme_sc_key})
unset(CMAKE_REQUIRED_LIBRARIES)
unset(CMAKE_REQUIRED_QUIET)
if(NOT UWME_SYSTEMC_LINKS_${_uwme_sc_key})
  message(FATAL_ERROR
    "SystemC (${_uwme_sc_where}) does not link with this compiler in C++${CMAKE_CXX_STANDARD}. "
    "The usual cause is a library built for another C++ standard (undefined sc_api_version_..._cxx...); "
    "see CMakeFiles/CMakeError.log. Rebuild SystemC with scripts/build_systemc.sh or choose another one "
    "(SYSTEMC_HOME, UWME_SYSTEMC=debian).")
endif()

if(NOT TARGET uwme_systemc)
  add_library(uwme_systemc INTERFACE)
  target_link_libraries(uwme_systemc INTERFACE ${_uwme_sc_target})
  add_library(uwme::systemc ALIAS uwme_systemc)
endif()
message(STATUS "SystemC: ${_uwme_sc_where}")
