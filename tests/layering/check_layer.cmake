# Compiles SOURCE with the include path INCLUDES ('|'-separated: a layer's include directories,
# its own and the layers below) and checks the outcome: EXPECT = "ok" (it compiles) or the name
# of the header that must be missing (the compiler must fail with "<header>: No such file").
string(REPLACE "|" ";" dirs "${INCLUDES}")
set(flags)
foreach(d IN LISTS dirs)
  if(d)
    list(APPEND flags "-I${d}")
  endif()
endforeach()
execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only ${flags} ${SOURCE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(EXPECT STREQUAL "ok")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${SOURCE} should compile with ${INCLUDES}:\n${err}")
  endif()
else()
  if(rc EQUAL 0)
    message(FATAL_ERROR "${SOURCE} compiled, but ${EXPECT} belongs to a higher layer")
  endif()
  if(NOT err MATCHES "${EXPECT}: No such file")
    message(FATAL_ERROR "${SOURCE} failed for another reason than the missing ${EXPECT}:\n${err}")
  endif()
endif()
