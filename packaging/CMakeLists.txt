# What the Debian package needs beyond the program (lintian's checks, run by .ci/package):
# the copyright file, the Debian changelog and the manual page, under share/doc/needlelab and
# share/man/man1. The manual page is made from the command table's help by manpage.sh
# (help2man) when help2man is installed (.ci/setup installs it).

set(_doc "${CMAKE_INSTALL_DATADIR}/doc/needlelab")
install(FILES copyright DESTINATION ${_doc})

# gzip -9n: the most compression and no time stamp, as Debian wants. Named changelog.gz, not
# changelog.Debian.gz: the version (0.2.0) has no Debian revision, so the package is native,
# and lintian wants a native package's changelog under that name
# (wrong-name-for-changelog-of-native-package).
add_custom_command(OUTPUT changelog.gz
  COMMAND gzip -9nc ${CMAKE_CURRENT_SOURCE_DIR}/changelog > changelog.gz
  DEPENDS changelog
  COMMENT "Compressing the Debian changelog")
add_custom_target(needlelab_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz DESTINATION ${_doc})

if(NEEDLELAB_BUILD_GUI)
  find_program(NEEDLELAB_HELP2MAN help2man)
  if(NEEDLELAB_HELP2MAN)
    add_custom_command(OUTPUT needlelab.1.gz
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/manpage.sh $<TARGET_FILE:needlelab>
              ${CMAKE_CURRENT_SOURCE_DIR}/needlelab.h2m ${CMAKE_CURRENT_BINARY_DIR}/needlelab.1.gz
      DEPENDS needlelab manpage.sh needlelab.h2m
      COMMENT "Making the manual page needlelab.1 (help2man over the commands' help)")
    add_custom_target(needlelab_manpage ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/needlelab.1.gz)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/needlelab.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  else()
    message(STATUS "help2man not found: no manual page (the Debian package check needs one)")
  endif()
endif()
