# SPDX-License-Identifier: GPL-3.0-or-later
# The Python package meshmrf: the extension _meshmrf and the pure-Python
# files, laid out in the build folder as installed, so that
# PYTHONPATH=<build>/python finds it.
pybind11_add_module(_meshmrf MODULE NO_EXTRAS src/module.cpp src/label.cpp src/segment.cpp)
target_link_libraries(_meshmrf PRIVATE meshmrf_app)
set(MESHMRF_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/meshmrf)
set_target_properties(_meshmrf PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MESHMRF_PYTHON_PACKAGE_DIR})
set(MESHMRF_PYTHON_FILES __init__.py __init__.pyi dask.py py.typed)
foreach(file IN LISTS MESHMRF_PYTHON_FILES)
  configure_file(meshmrf/${file} ${MESHMRF_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

# Default: the site-packages of the interpreter CMake found.
set(MESHMRF_PYTHON_INSTALL_DIR "${Python3_SITEARCH}" CACHE PATH
    "Folder the Python package meshmrf is installed into (default: the interpreter's site-packages)")
install(TARGETS _meshmrf LIBRARY DESTINATION ${MESHMRF_PYTHON_INSTALL_DIR}/meshmrf)
list(TRANSFORM MESHMRF_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/meshmrf/)
install(FILES ${MESHMRF_PYTHON_FILES} DESTINATION ${MESHMRF_PYTHON_INSTALL_DIR}/meshmrf)
