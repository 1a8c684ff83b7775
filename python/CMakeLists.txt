# The Python module `mgdriver` (pybind11): python/mgdriver (pure Python) + the extension mgdriver._core
# linked with the static library.  Built into ${CMAKE_BINARY_DIR}/python (PYTHONPATH=build/python);
# `cmake --install` puts it in the interpreter's site-packages under the install prefix.
#
# The interpreter is Debian's /usr/bin/python3 when it exists (python3-dev, python3-numpy, pybind11-dev and
# python3-pytest are Debian packages for it; a python3 earlier on PATH, e.g. pyenv's, lacks them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the mgdriver module")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "mgdriver: the Python module is not built (needs python3-dev and pybind11-dev; "
                  "-DMGD_PYTHON=OFF silences this)")
  return()
endif()

set(MGD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
# NO_EXTRAS: no link-time optimisation or stripping (the module is one small file; LTO only slows its link).
pybind11_add_module(mgdriver_python MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(mgdriver_python PRIVATE mgd)
target_compile_options(mgdriver_python PRIVATE ${MGD_WARNINGS})
set_target_properties(mgdriver_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${MGD_PYTHON_DIR}/mgdriver)

# The pure-Python files, copied next to the extension at build time.
set(MGD_PY_SOURCES __init__.py _errors.py _api.py _material.py _path.py _source.py)
set(_copied)
foreach(f ${MGD_PY_SOURCES})
  add_custom_command(OUTPUT ${MGD_PYTHON_DIR}/mgdriver/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/mgdriver/${f} ${MGD_PYTHON_DIR}/mgdriver/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mgdriver/${f})
  list(APPEND _copied ${MGD_PYTHON_DIR}/mgdriver/${f})
endforeach()
add_custom_target(mgdriver_python_files ALL DEPENDS ${_copied})
add_dependencies(mgdriver_python mgdriver_python_files)

# Install into the interpreter's site-packages under CMAKE_INSTALL_PREFIX: Debian's python3 lists
# PREFIX/lib/python3.X/dist-packages for /usr/local (the default prefix), so `import mgdriver` works there
# with no PYTHONPATH.  Override with -DMGD_PYTHON_INSTALL_DIR=... (relative to the prefix, or absolute).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
    "import site,sys,os; p=os.path.realpath(sys.argv[1]); c=[s for s in site.getsitepackages() if os.path.realpath(s).startswith(p + os.sep)]; print(os.path.relpath(c[0], p) if c else 'lib/python%d.%d/site-packages' % sys.version_info[:2])"
    ${CMAKE_INSTALL_PREFIX}
  OUTPUT_VARIABLE _mgd_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(MGD_PYTHON_INSTALL_DIR ${_mgd_site} CACHE STRING "Where `cmake --install` puts the mgdriver Python package")
install(TARGETS mgdriver_python LIBRARY DESTINATION ${MGD_PYTHON_INSTALL_DIR}/mgdriver)
list(TRANSFORM MGD_PY_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/mgdriver/ OUTPUT_VARIABLE _py_files)
install(FILES ${_py_files} DESTINATION ${MGD_PYTHON_INSTALL_DIR}/mgdriver)

# pytest through ctest (tests/python: one ctest per file, so ctest -j runs them side by side).
if(MGD_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE _mgd_pytest_missing
                  OUTPUT_QUIET ERROR_QUIET)
  if(_mgd_pytest_missing)
    message(WARNING "mgdriver: the Python tests are not added (${Python3_EXECUTABLE} lacks pytest or numpy: "
                    "apt-get install python3-pytest python3-numpy)")
  else()
    file(GLOB _mgd_py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(t ${_mgd_py_tests})
      get_filename_component(name ${t} NAME_WE)
      string(REGEX REPLACE "^test_" "" name ${name})
      add_test(NAME python.${name}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 120
        ENVIRONMENT "PYTHONPATH=${MGD_PYTHON_DIR};MGD_CLI=$<TARGET_FILE:mgdriver>;MGD_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
    endforeach()
    # The example (examples/sweep_s1_ajc.py) run headless: it must write its PNG.
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import matplotlib" RESULT_VARIABLE _mgd_mpl_missing
                    OUTPUT_QUIET ERROR_QUIET)
    if(_mgd_mpl_missing)
      message(WARNING "mgdriver: python.example_sweep_s1_ajc is not added (apt-get install python3-matplotlib)")
    else()
    add_test(NAME python.example_sweep_s1_ajc
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/sweep_s1_ajc.py
                     --path ${PROJECT_SOURCE_DIR}/paths/copper_uniaxial_strain_1e3.path
                     -o ${CMAKE_CURRENT_BINARY_DIR}/sweep_s1_ajc.png --check
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.example_sweep_s1_ajc PROPERTIES LABELS python TIMEOUT 120
      ENVIRONMENT "PYTHONPATH=${MGD_PYTHON_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
    endif()
  endif()
endif()
