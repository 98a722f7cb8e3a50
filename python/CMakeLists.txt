# The Python module (pybind11): import ovallab from build/python. The engine's static libraries
# are built position-independent for it (the top-level CMakeLists sets that).
set(OVALLAB_PY_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(_ovallab module.cpp fabric.cpp)
target_link_libraries(_ovallab PRIVATE ovallab_frames ovallab_options)
if(OVALLAB_RENDER)
  target_link_libraries(_ovallab PRIVATE ovallab_render)
  target_compile_definitions(_ovallab PRIVATE OVALLAB_HAVE_RENDER=1)
endif()
set_target_properties(_ovallab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${OVALLAB_PY_DIR}/ovallab)
# the package's Python side beside the module, so that PYTHONPATH=build/python finds both
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/ovallab/__init__.py ${OVALLAB_PY_DIR}/ovallab/__init__.py COPYONLY)

# installed where Debian's python3 finds packages: PREFIX/lib/python3/dist-packages for /usr (the
# Debian package's), PREFIX/lib/python3.X/dist-packages otherwise (Debian's /usr/local scheme, on
# sys.path). Chosen at install time from the prefix installed into, so that `cmake --install
# --prefix /usr` and cpack (which installs the build into /usr) agree whatever the build's prefix.
set(py_doc "where cmake --install puts the ovallab package, relative to the prefix (empty: chosen by the prefix)")
set(OVALLAB_PYTHON_INSTALL_DIR "" CACHE STRING "${py_doc}")
# the automatic choice that older build directories' caches kept: chosen at install time now
if(OVALLAB_PYTHON_INSTALL_DIR MATCHES "^lib/python3(\\.[0-9]+)?/dist-packages$")
  set(OVALLAB_PYTHON_INSTALL_DIR "" CACHE STRING "${py_doc}" FORCE)
endif()
install(CODE "
  set(ovallab_python_dir \"${OVALLAB_PYTHON_INSTALL_DIR}\")
  if(NOT ovallab_python_dir AND CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
    set(ovallab_python_dir lib/python3/dist-packages)
  elseif(NOT ovallab_python_dir)
    set(ovallab_python_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
  endif()")
install(TARGETS _ovallab LIBRARY DESTINATION "\${ovallab_python_dir}/ovallab")
install(FILES ovallab/__init__.py DESTINATION "\${ovallab_python_dir}/ovallab")
