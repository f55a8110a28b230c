# gnep_internal_options: warnings and sanitizers for gnep's own targets only (never pushed onto consumers).
add_library(gnep_internal_options INTERFACE)
target_compile_options(gnep_internal_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<AND:$<BOOL:${GNEP_WARNINGS_AS_ERRORS}>,$<CXX_COMPILER_ID:GNU,Clang>>:-Werror>)
if(GNEP_SANITIZE)
  target_compile_options(gnep_internal_options INTERFACE -fsanitize=${GNEP_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(gnep_internal_options INTERFACE -fsanitize=${GNEP_SANITIZE})
  target_compile_definitions(gnep_internal_options INTERFACE GNEP_SANITIZED=1)
endif()
