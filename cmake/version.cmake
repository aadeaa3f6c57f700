# Writes version.cpp with the code's identity; rewrites it only when the identity changes.
cmake_policy(SET CMP0007 NEW)
# A clean checkout is its git revision. A tree with uncommitted or untracked sources (lib/, bin/,
# cmake/, CMakeLists.txt) gets "<revision>-dirty+src.<hash>", the hash over those files' paths
# and contents, so two different uncommitted trees never share an identity (episode hashes and
# model metadata carry it).
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE REV OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE RC)
if(NOT RC EQUAL 0 OR REV STREQUAL "")
  set(REV "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=all -- lib bin cmake CMakeLists.txt
                  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE CHANGED ERROR_QUIET)
  if(NOT CHANGED STREQUAL "")
    execute_process(COMMAND git ls-files --cached --others --exclude-standard -- lib bin cmake
                            CMakeLists.txt
                    WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE FILES ERROR_QUIET)
    string(REPLACE "\n" ";" FILES "${FILES}")
    list(SORT FILES)
    set(DIGESTS "")
    foreach(F IN LISTS FILES)
      if(NOT F STREQUAL "" AND EXISTS ${SRC}/${F})
        file(SHA256 ${SRC}/${F} H)
        string(APPEND DIGESTS "${F} ${H}\n")
      endif()
    endforeach()
    string(SHA256 ALL "${DIGESTS}")
    string(SUBSTRING ${ALL} 0 12 ALL)
    if(NOT REV MATCHES "-dirty$")
      set(REV "${REV}-dirty")  # untracked sources only
    endif()
    set(REV "${REV}+src.${ALL}")
  endif()
endif()
set(TEXT "namespace imaginav { const char* GitRevision() { return \"${REV}\"; } }\n")
if(EXISTS ${OUT})
  file(READ ${OUT} OLD)
endif()
if(NOT "${OLD}" STREQUAL "${TEXT}")
  file(WRITE ${OUT} "${TEXT}")
endif()
