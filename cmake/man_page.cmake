# Writes OUT, the gzipped man page of a program made by help2man from its --help and --version,
# at build time:
#   cmake -DHELP2MAN=... -DGZIP=... -DBINDIR=dir -DPROGRAM=name -DNAME="one line" -DVERSION=0.2.0
#         -DOUT=name.1.gz [-DSUBCOMMANDS=ON] -P man_page.cmake
# VERSION is the page's footer (--version's whole line, with the commit, would not fit there).
# The program runs as `name` from BINDIR on the PATH, so that its usage line names it and not the
# build tree. With SUBCOMMANDS, each subcommand listed by `name --help` (CLI11's "Subcommands:")
# gets its own --help in a COMMANDS section: `man ovallab` tells every option of every command.
set(ENV{PATH} "${BINDIR}:$ENV{PATH}")
get_filename_component(dir "${OUT}" DIRECTORY)
set(page "${dir}/${PROGRAM}.1")
set(include_file "${dir}/${PROGRAM}.h2m")
set(include)

if(SUBCOMMANDS)
  execute_process(COMMAND ${PROGRAM} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${PROGRAM} --help failed (${rc})")
  endif()
  string(REGEX REPLACE ".*\nSubcommands:\n" "" listed "${help}")
  string(REGEX MATCHALL "(^|\n)  [a-z][a-z-]*" names "${listed}")
  set(text "[COMMANDS]\n")
  foreach(name IN LISTS names)
    string(STRIP "${name}" name)
    execute_process(COMMAND ${PROGRAM} ${name} --help OUTPUT_VARIABLE sub RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${PROGRAM} ${name} --help failed (${rc})")
    endif()
    # roff: backslashes escaped, and no line may start with a control character
    string(REPLACE "\\" "\\e" sub "${sub}")
    string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" sub "${sub}")
    string(APPEND text ".SS ${name}\n.nf\n${sub}.fi\n")
  endforeach()
  file(WRITE "${include_file}" "${text}")
  set(include --include=${include_file})
endif()

execute_process(COMMAND ${HELP2MAN} --no-info --name=${NAME} --version-string=${VERSION} ${include} --output=${page} ${PROGRAM}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed on ${PROGRAM} (${rc})")
endif()
# gzip -n: no name or time stamp in the archive, as Debian's man pages are
execute_process(COMMAND ${GZIP} -9nf "${page}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip failed on ${page} (${rc})")
endif()
