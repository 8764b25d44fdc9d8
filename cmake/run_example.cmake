# ctest driver for an example: runs EXE, fails unless it exits 0 and its
# output (stdout and stderr together) matches every regular expression in
# EXPECT (a ;-list).
#
#   cmake -DEXE=path -DEXPECT="re1;re2" -P run_example.cmake
execute_process(COMMAND "${EXE}" RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${EXE} exited with ${status}\n${out}${err}")
endif()
foreach(re IN LISTS EXPECT)
  if(NOT "${out}${err}" MATCHES "${re}")
    message(FATAL_ERROR "${EXE}: the output does not match \"${re}\":\n${out}${err}")
  endif()
endforeach()
