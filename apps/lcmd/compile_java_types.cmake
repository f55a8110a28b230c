# javac over every generated .java file below SRC (file lists are only known after lcm-gen ran).
file(GLOB_RECURSE sources "${SRC}/*.java")
execute_process(COMMAND "${JAVAC}" -nowarn -cp "${CLASSPATH}" -d "${OUT}" ${sources} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "javac failed on the gnep_lcm types")
endif()
