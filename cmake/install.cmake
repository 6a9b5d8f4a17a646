# Installation, and the tool's start-up time.
#
#   cmake --install build/release --prefix P
# installs
#   P/include/bubblecast/*.h                       the public headers
#   P/lib/libbubblecast.a, libbubblecast.so.X.Y.Z  the library, static and shared
#   P/bin/bubblecast                               the command-line tool
#   P/lib/pkgconfig/bubblecast.pc                  pkg-config (--static for libbubblecast.a)
#   P/lib/cmake/bubblecast/                        find_package(bubblecast): the imported
#                                                  targets bubblecast::bubblecast (shared)
#                                                  and bubblecast::static
#   P/share/doc/bubblecast/                        LICENSE, CITATION.cff, the C example
# (lib is GNUInstallDirs' CMAKE_INSTALL_LIBDIR, chosen at configure time: lib/x86_64-linux-gnu
# on Debian for a build configured with -DCMAKE_INSTALL_PREFIX=/usr).
#
# The CMake package is written by hand rather than by install(EXPORT). The library targets
# carry build-tree usage requirements that an export cannot take as they are: the include
# directory is a path in the source tree, the PkgConfig:: targets exist only in this build's
# scope, and the SuiteSparse libraries are absolute paths found on the build machine. The
# hand-written config finds every dependency again on the machine that uses it
# (pkg_check_modules, find_library, find_package(OpenMP)), so an installed tree can be moved
# (every path is relative to the config file), and the shared target carries no link
# dependencies at all: the public headers include no third-party header, and
# libbubblecast.so records its own (DT_NEEDED), so a program linking it is not over-linked.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---- the shared library's version --------------------------------------------------------
# Before 1.0 each minor version may change the ABI, so the soname carries major.minor
# (libbubblecast.so.0.1); from 1.0 on, the major version alone.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(BC_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(BC_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(bubblecast_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${BC_SOVERSION})

# ---- the files ----------------------------------------------------------------------------
install(TARGETS bubblecast_static bubblecast_shared
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS bubblecast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/bubblecast DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/examples/c DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# ---- pkg-config -----------------------------------------------------------------------------
# The modules with a .pc file go to Requires.private; SuiteSparse (no .pc on Debian 12),
# OpenMP's runtime and libm to Libs.private, so that
#   cc prog.c $(pkg-config --cflags --libs bubblecast)    links libbubblecast.so, and
#   cc prog.c $(pkg-config --cflags bubblecast) -Wl,-Bstatic -lbubblecast -Wl,-Bdynamic \
#      $(pkg-config --static --libs bubblecast)           links libbubblecast.a and all it needs
# (with both installed the linker takes the shared library for -lbubblecast unless told
# otherwise: docs/install.md).
set(BC_PC_LIBS_PRIVATE "")
foreach(lib ${UMFPACK_LIBRARY} ${CHOLMOD_LIBRARY} ${LDL_LIBRARY} ${AMD_LIBRARY}
            ${SUITESPARSECONFIG_LIBRARY})
  get_filename_component(dir ${lib} DIRECTORY)
  get_filename_component(name ${lib} NAME_WE)
  string(REGEX REPLACE "^lib" "" name ${name})
  list(FIND CMAKE_C_IMPLICIT_LINK_DIRECTORIES ${dir} implicit)
  if(implicit EQUAL -1)
    string(APPEND BC_PC_LIBS_PRIVATE " -L${dir}")
  endif()
  string(APPEND BC_PC_LIBS_PRIVATE " -l${name}")
endforeach()
foreach(name ${OpenMP_C_LIB_NAMES})
  string(APPEND BC_PC_LIBS_PRIVATE " -l${name}")
endforeach()
# dlopen (FFmpeg is opened when a video is first written, src/io/video.c: not a link
# dependency; in the C library itself from glibc 2.34).
foreach(name ${CMAKE_DL_LIBS})
  string(APPEND BC_PC_LIBS_PRIVATE " -l${name}")
endforeach()
string(APPEND BC_PC_LIBS_PRIVATE " -lm")
string(STRIP "${BC_PC_LIBS_PRIVATE}" BC_PC_LIBS_PRIVATE)

if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(BC_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
else()
  set(BC_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(BC_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(BC_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
# The prefix is the one given at install time (cmake --install --prefix P), so the file is
# written then, from this template.
file(WRITE ${CMAKE_BINARY_DIR}/install/bubblecast.pc.in
"prefix=@BC_PC_PREFIX@
exec_prefix=\${prefix}
libdir=${BC_PC_LIBDIR}
includedir=${BC_PC_INCLUDEDIR}

Name: bubblecast
Description: Design, simulation and programming of bubble-cast soft actuators (Jones et al., Nature 599, 229, 2021)
Version: ${PROJECT_VERSION}
Requires.private: gsl libcjson cairo lapacke nlopt
Cflags: -I\${includedir}
Libs: -L\${libdir} -lbubblecast
Libs.private: ${BC_PC_LIBS_PRIVATE}
")
install(CODE "
set(BC_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
configure_file(\"${CMAKE_BINARY_DIR}/install/bubblecast.pc.in\"
               \"${CMAKE_BINARY_DIR}/install/bubblecast.pc\" @ONLY)
")
install(FILES ${CMAKE_BINARY_DIR}/install/bubblecast.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- the CMake package ----------------------------------------------------------------------
set(BC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/bubblecast)
file(WRITE ${CMAKE_BINARY_DIR}/install/bubblecastConfig.cmake.in [=[
# bubblecast: find_package(bubblecast [VERSION] [REQUIRED] [COMPONENTS static])
# Imported targets:
#   bubblecast::bubblecast  the shared library (its dependencies are its own: DT_NEEDED)
#   bubblecast::static      the static library, with its dependencies found on this machine
#                           (pkg-config: gsl libcjson cairo lapacke nlopt; SuiteSparse's
#                           umfpack cholmod ldl amd suitesparseconfig; OpenMP; libdl, libm).
#                           FFmpeg (motion videos) is opened at run time, not linked.
# Component "static": fail unless bubblecast::static could be made.
@PACKAGE_INIT@

set(_bubblecast_libdir "@PACKAGE_CMAKE_INSTALL_LIBDIR@")
set(_bubblecast_includedir "@PACKAGE_CMAKE_INSTALL_INCLUDEDIR@")

if(NOT TARGET bubblecast::bubblecast)
  add_library(bubblecast::bubblecast SHARED IMPORTED)
  set_target_properties(bubblecast::bubblecast PROPERTIES
    IMPORTED_LOCATION "${_bubblecast_libdir}/@BC_SHARED_FILE@"
    IMPORTED_SONAME "@BC_SHARED_SONAME@"
    INTERFACE_INCLUDE_DIRECTORIES "${_bubblecast_includedir}")
endif()
set(bubblecast_shared_FOUND TRUE)

if(NOT TARGET bubblecast::static)
  set(_bubblecast_missing "")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    foreach(_m gsl libcjson cairo lapacke nlopt)
      pkg_check_modules(_bubblecast_${_m} QUIET IMPORTED_TARGET ${_m})
      if(NOT _bubblecast_${_m}_FOUND)
        list(APPEND _bubblecast_missing ${_m})
      endif()
    endforeach()
  else()
    list(APPEND _bubblecast_missing pkg-config)
  endif()
  set(_bubblecast_suitesparse "")
  foreach(_l umfpack cholmod ldl amd suitesparseconfig)
    find_library(BUBBLECAST_${_l}_LIBRARY ${_l})
    if(BUBBLECAST_${_l}_LIBRARY)
      list(APPEND _bubblecast_suitesparse ${BUBBLECAST_${_l}_LIBRARY})
    else()
      list(APPEND _bubblecast_missing ${_l})
    endif()
  endforeach()
  find_package(OpenMP QUIET COMPONENTS C)
  if(NOT OpenMP_C_FOUND)
    list(APPEND _bubblecast_missing "OpenMP (C)")
  endif()
  if(_bubblecast_missing)
    set(bubblecast_static_FOUND FALSE)
    string(REPLACE ";" ", " _bubblecast_missing "${_bubblecast_missing}")
    set(bubblecast_NOT_FOUND_MESSAGE
        "bubblecast::static needs ${_bubblecast_missing}, not found on this machine")
  else()
    add_library(bubblecast::static STATIC IMPORTED)
    set_target_properties(bubblecast::static PROPERTIES
      IMPORTED_LOCATION "${_bubblecast_libdir}/@BC_STATIC_FILE@"
      IMPORTED_LINK_INTERFACE_LANGUAGES C
      INTERFACE_INCLUDE_DIRECTORIES "${_bubblecast_includedir}"
      INTERFACE_LINK_LIBRARIES
        "PkgConfig::_bubblecast_gsl;PkgConfig::_bubblecast_libcjson;PkgConfig::_bubblecast_cairo;PkgConfig::_bubblecast_lapacke;PkgConfig::_bubblecast_nlopt;OpenMP::OpenMP_C;${_bubblecast_suitesparse};@CMAKE_DL_LIBS@;m")
    set(bubblecast_static_FOUND TRUE)
  endif()
  unset(_bubblecast_missing)
  unset(_bubblecast_suitesparse)
else()
  set(bubblecast_static_FOUND TRUE)
endif()

check_required_components(bubblecast)
]=])
# The libraries' file names (libbubblecast.so.0.1.0, its soname) as this build makes them:
# generator expressions, evaluated by file(GENERATE).
set(BC_SHARED_FILE "$<TARGET_FILE_NAME:bubblecast_shared>")
set(BC_SHARED_SONAME "$<TARGET_SONAME_FILE_NAME:bubblecast_shared>")
set(BC_STATIC_FILE "$<TARGET_FILE_NAME:bubblecast_static>")
configure_package_config_file(${CMAKE_BINARY_DIR}/install/bubblecastConfig.cmake.in
  ${CMAKE_BINARY_DIR}/install/bubblecastConfig.cmake.gen
  INSTALL_DESTINATION ${BC_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/install/bubblecastConfig.cmake
     INPUT ${CMAKE_BINARY_DIR}/install/bubblecastConfig.cmake.gen)
# Before 1.0 a minor version may break the API: only the same major.minor is compatible.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(BC_COMPATIBILITY SameMinorVersion)
else()
  set(BC_COMPATIBILITY SameMajorVersion)
endif()
write_basic_package_version_file(${CMAKE_BINARY_DIR}/install/bubblecastConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${BC_COMPATIBILITY})
install(FILES ${CMAKE_BINARY_DIR}/install/bubblecastConfig.cmake
              ${CMAKE_BINARY_DIR}/install/bubblecastConfigVersion.cmake
        DESTINATION ${BC_CMAKE_DIR})

# ---- the tool's start-up ----------------------------------------------------------------------
# A `bubblecast cast` process is mostly start-up: linked against the shared libraries it
# maps about 40 of them (cairo alone brings fontconfig, freetype, png, pixman, X11 and xcb;
# LAPACK brings gfortran and quadmath; CHOLMOD brings METIS and four orderings) and the
# dynamic loader resolves their symbols, about 3 ms before main against 0.15 ms for the cast
# itself (bench/bench_start.c, docs/install.md). So the tool - the executable only, never
# the libraries - links the static archive of every dependency that ships one, and the
# shared libraries the archives leave unused are dropped (--as-needed): what remains is
# libc, libm, cJSON and NLopt (Debian ships no archive of those two). Each pkg-config module
# is taken static only if every library of its static list has an archive, so a missing
# archive never leaves a symbol unresolved; the compiler's runtime libraries (gfortran,
# quadmath, gomp, libgcc) come from the compiler. Off under the sanitizers, and for the
# valgrind build, whose suppressions name the shared libraries (tests/valgrind).
option(BC_STATIC_TOOL "Link the bubblecast tool against the static archives of its dependencies (faster start-up)" ON)
if(BC_STATIC_TOOL AND NOT BC_SANITIZE AND NOT BC_VALGRIND AND CMAKE_C_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set(bc_system_libs m c dl rt pthread)
  # An archive in the compiler's directory (libgfortran.a, libgomp.a...), or empty.
  function(bc_compiler_archive name out)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=lib${name}.a
                    OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(IS_ABSOLUTE "${path}" AND EXISTS "${path}")
      set(${out} "${path}" PARENT_SCOPE)
    else()
      set(${out} "" PARENT_SCOPE)
    endif()
  endfunction()
  # The archives of a list of library names, in link order (each kept at its last place, so
  # that it follows whatever needs it), or empty if one has none.
  function(bc_archives out)
    set(names ${ARGN})
    list(REMOVE_ITEM names ${bc_system_libs})
    list(REVERSE names)
    list(REMOVE_DUPLICATES names)
    list(REVERSE names)
    set(paths "")
    foreach(n ${names})
      string(MAKE_C_IDENTIFIER "${n}" id)
      find_library(BC_ARCHIVE_${id} NAMES lib${n}.a)
      if(NOT BC_ARCHIVE_${id})
        bc_compiler_archive(${n} BC_ARCHIVE_${id})
      endif()
      if(NOT BC_ARCHIVE_${id})
        set(${out} "" PARENT_SCOPE)
        return()
      endif()
      list(APPEND paths ${BC_ARCHIVE_${id}})
    endforeach()
    set(${out} "${paths}" PARENT_SCOPE)
  endfunction()

  set(bc_tool_archives "")
  set(bc_tool_static "")
  bc_archives(a ${GSL_STATIC_LIBRARIES})
  if(a)
    list(APPEND bc_tool_archives ${a})
    list(APPEND bc_tool_static gsl)
  endif()
  bc_archives(a ${CAIRO_STATIC_LIBRARIES})
  if(a)
    list(APPEND bc_tool_archives ${a})
    list(APPEND bc_tool_static cairo)
  endif()
  # CHOLMOD's archive needs its orderings and LAPACK; UMFPACK needs CHOLMOD and AMD. METIS
  # (no archive) is not needed: the archive's partitioning objects are never pulled in.
  bc_archives(a umfpack cholmod ccolamd camd colamd ldl amd suitesparseconfig
              ${LAPACKE_STATIC_LIBRARIES} lapack blas gfortran quadmath)
  if(a)
    list(APPEND bc_tool_archives ${a})
    list(APPEND bc_tool_static "SuiteSparse, LAPACK")
  endif()
  bc_archives(a gomp)
  if(a)
    list(APPEND bc_tool_archives ${a})
    list(APPEND bc_tool_static OpenMP)
  endif()
  if(bc_tool_archives)
    # Direct link items come before the library's own (shared) dependencies on the link
    # line, so the archives resolve every symbol they hold and --as-needed drops the rest.
    target_link_libraries(bubblecast PRIVATE ${bc_tool_archives})
    target_link_options(bubblecast PRIVATE -Wl,--as-needed -static-libgcc)
    string(REPLACE ";" ", " bc_tool_static "${bc_tool_static}")
    message(STATUS "bubblecast tool: static ${bc_tool_static} (BC_STATIC_TOOL)")
  else()
    message(STATUS "bubblecast tool: no static archives of its dependencies found; shared")
  endif()
endif()
