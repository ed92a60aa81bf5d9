# Link statically the libraries that Debian ships as archives too (issue 14, start-up time).
#
# Each shared C++ library costs the dynamic loader its relocations and runs its static
# initialisers at every start of `eelab`, whatever the command: libpagmo.so alone registers its
# whole catalogue with Boost.Serialization (about 60 ms of `eelab --version` on the 2-core dev
# machine). From an archive the linker takes only the objects eelab calls. The archives come from
# the same -dev packages as the shared libraries (libpagmo-dev, libboost-serialization-dev,
# libsundials-dev, libyaml-cpp-dev, libsqlite3-dev), so no package is added.
#
# OpenSSL (CMakeLists.txt, find_package(OpenSSL)) stays shared: libpq5 (in the PostgreSQL module,
# loaded for a postgresql:// store) loads libssl.so.3 too, and a static copy would be a second
# OpenSSL in the process, patched only by relinking. libpqxx and libpq are no part of eelab's own
# start: they are the module's (CMakeLists.txt, eelab_postgres).
#
# Defines eelab::sundials, eelab::yaml_cpp, eelab::sqlite3 and eelab::pagmo; with
# -DEELAB_STATIC_DEPS=OFF they are the shared libraries.
option(EELAB_STATIC_DEPS "Link SUNDIALS, yaml-cpp, SQLite, pagmo and Boost.Serialization from their archives" ON)

function(eelab_static_or_shared name archive shared)
  set(path "")
  if(EELAB_STATIC_DEPS)
    find_library(EELAB_${name}_ARCHIVE NAMES ${archive} NO_CACHE)
    set(path "${EELAB_${name}_ARCHIVE}")
  endif()
  add_library(eelab::${name} INTERFACE IMPORTED GLOBAL)
  if(path)
    target_link_libraries(eelab::${name} INTERFACE "${path}" ${ARGN})
    message(STATUS "eelab: ${name} from ${path}")
  else()
    target_link_libraries(eelab::${name} INTERFACE ${shared})
  endif()
endfunction()

# SUNDIALS: CVODES and the serial vector, dense matrix and linear solver, fixed-point solver.
add_library(eelab::sundials INTERFACE IMPORTED GLOBAL)
foreach(part cvodes nvecserial sunlinsoldense sunmatrixdense sunnonlinsolfixedpoint)
  if(EELAB_STATIC_DEPS AND TARGET SUNDIALS::${part}_static)
    target_link_libraries(eelab::sundials INTERFACE SUNDIALS::${part}_static)
  else()
    target_link_libraries(eelab::sundials INTERFACE SUNDIALS::${part}_shared)
  endif()
endforeach()

eelab_static_or_shared(yaml_cpp libyaml-cpp.a yaml-cpp)
eelab_static_or_shared(sqlite3 libsqlite3.a SQLite::SQLite3 ${CMAKE_DL_LIBS} m Threads::Threads)
get_target_property(_eelab_sqlite_inc SQLite::SQLite3 INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(eelab::sqlite3 INTERFACE ${_eelab_sqlite_inc})

# pagmo2: its archive needs Boost.Serialization (also from its archive) and oneTBB (shared: Debian
# ships no libtbb.a).
find_package(pagmo 2.18 REQUIRED)
add_library(eelab::pagmo INTERFACE IMPORTED GLOBAL)
find_library(EELAB_PAGMO_ARCHIVE NAMES libpagmo.a NO_CACHE)
find_library(EELAB_BOOST_SERIALIZATION_ARCHIVE NAMES libboost_serialization.a NO_CACHE)
find_package(TBB QUIET)
if(EELAB_STATIC_DEPS AND EELAB_PAGMO_ARCHIVE AND EELAB_BOOST_SERIALIZATION_ARCHIVE AND TARGET TBB::tbb)
  get_target_property(_eelab_pagmo_inc Pagmo::pagmo INTERFACE_INCLUDE_DIRECTORIES)
  target_include_directories(eelab::pagmo INTERFACE ${_eelab_pagmo_inc})
  target_link_libraries(eelab::pagmo INTERFACE "${EELAB_PAGMO_ARCHIVE}" "${EELAB_BOOST_SERIALIZATION_ARCHIVE}"
                        TBB::tbb Threads::Threads Boost::boost Eigen3::Eigen)
  message(STATUS "eelab: pagmo from ${EELAB_PAGMO_ARCHIVE}")
else()
  target_link_libraries(eelab::pagmo INTERFACE Pagmo::pagmo)
endif()
