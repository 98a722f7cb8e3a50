# What the lab installs beside its binaries, and its Debian package:
#   man pages of ovallab and ovallab-gui, made at build time from their --help by help2man;
#   the GUI's menu entry (a freedesktop .desktop file) and its icon;
#   `cpack -G DEB` in the build directory: ovallab_<version>_amd64.deb for /usr, its Debian
#   dependencies found by dpkg-shlibdeps from the binaries, plus Python's.

# man pages (Debian: help2man)
find_program(OVALLAB_HELP2MAN help2man)
find_program(OVALLAB_GZIP gzip)
set(man_dir ${PROJECT_BINARY_DIR}/man)
set(man_pages)
if(OVALLAB_HELP2MAN AND OVALLAB_GZIP)
  file(MAKE_DIRECTORY ${man_dir})
  # program, one line for NAME, whether it has subcommands
  set(programs "ovallab|DEM of oval grains in a periodic cell, headless: runs, figures, sweeps|ON")
  if(TARGET ovallab-gui)
    list(APPEND programs "ovallab-gui|the ovallab lab window: a DEM of oval grains stepped and drawn live|OFF")
  endif()
  foreach(entry IN LISTS programs)
    string(REPLACE "|" ";" entry "${entry}")
    list(GET entry 0 program)
    list(GET entry 1 name)
    list(GET entry 2 subcommands)
    add_custom_command(
      OUTPUT ${man_dir}/${program}.1.gz
      COMMAND ${CMAKE_COMMAND} -DHELP2MAN=${OVALLAB_HELP2MAN} -DGZIP=${OVALLAB_GZIP} -DBINDIR=$<TARGET_FILE_DIR:${program}>
              -DPROGRAM=${program} "-DNAME=${name}" -DVERSION=${PROJECT_VERSION} -DOUT=${man_dir}/${program}.1.gz -DSUBCOMMANDS=${subcommands}
              -P ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
      DEPENDS ${program} ${PROJECT_SOURCE_DIR}/cmake/man_page.cmake
      COMMENT "Man page of ${program} (help2man)"
      VERBATIM)
    list(APPEND man_pages ${man_dir}/${program}.1.gz)
  endforeach()
  add_custom_target(man_pages ALL DEPENDS ${man_pages})
  add_dependencies(lab man_pages)
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man pages (apt-get install help2man)")
endif()

# the GUI in the desktop's menu
if(TARGET ovallab-gui)
  install(FILES packaging/ovallab-gui.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES packaging/ovallab.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()

# the Debian package
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ovallab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "ovallab developers <ovallab@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "interactive visual lab for the discrete element method of oval grains")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "2D oval grains in a periodic cell, compressed and sheared cyclically: the\n"
       "command line ovallab runs a scene headless (series, snapshots, checkpoints,\n"
       "frames, report figures as PNG, PDF or SVG, sweeps); the window ovallab-gui\n"
       "steps it live with its force chains and q/p loops; the Python package\n"
       "ovallab drives the same engine.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # ovallab_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_STRIP_FILES ON)
# the libraries the binaries and the Python module link, as Debian packages (dpkg-shlibdeps) ...
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# ... and what no binary links: the Python the module is built for, numpy for its arrays
if(OVALLAB_PYTHON)
  math(EXPR py_next "${Python_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}~), python3 (<< ${Python_VERSION_MAJOR}.${py_next}), python3-numpy")
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-pandas, ffmpeg")
endif()
include(CPack)
