# The Python module (pybind11): import ovallab from build/python. The engine's static libraries
# are built position-independent for it (the top-level CMakeLists sets that).
set(OVALLAB_PY_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(_ovallab module.cpp)
target_link_libraries(_ovallab PRIVATE ovallab_frames ovallab_options)
if(OVALLAB_RENDER)
  target_link_libraries(_ovallab PRIVATE ovallab_render)
  target_compile_definitions(_ovallab PRIVATE OVALLAB_HAVE_RENDER=1)
endif()
set_target_properties(_ovallab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${OVALLAB_PY_DIR}/ovallab)
# the package's Python side beside the module, so that PYTHONPATH=build/python finds both
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/ovallab/__init__.py ${OVALLAB_PY_DIR}/ovallab/__init__.py COPYONLY)
