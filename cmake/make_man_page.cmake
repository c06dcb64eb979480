# Writes the vkmorph(1) man page from the program's own help texts, so the page and `--help`
# cannot drift: `vkmorph --help`, then `vkmorph COMMAND --help` for every command that help
# lists, each as a preformatted block.
#   cmake -DVKMORPH=path/to/vkmorph -DOUTPUT=vkmorph.1 -DVERSION=0.1.0 -P make_man_page.cmake

# roff: a backslash is \e, and a line that starts with . or ' would be a request: \& guards it.
function(roff_block text out)
    string(REPLACE "\\" "\\e" text "${text}")
    string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
    set(${out} ".nf\n${text}\n.fi\n" PARENT_SCOPE)
endfunction()

function(help_of out)
    # Not a terminal, so the help is wrapped to 80 columns.
    execute_process(COMMAND ${VKMORPH} ${ARGN} --help OUTPUT_VARIABLE text RESULT_VARIABLE rc
                    ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "${VKMORPH} ${ARGN} --help failed (${rc}): ${err}")
    endif()
    string(STRIP "${text}" text)
    set(${out} "${text}" PARENT_SCOPE)
endfunction()

help_of(main)
# The commands: the indented names under the subcommands heading of the main help.
string(REGEX MATCH "[Ss][Uu][Bb][Cc][Oo][Mm][Mm][Aa][Nn][Dd][Ss]:\n.*" listing "${main}")
string(REGEX MATCHALL "\n  [a-z]+" names "${listing}")
set(commands "")
foreach(name IN LISTS names)
    string(STRIP "${name}" name)
    list(APPEND commands ${name})
endforeach()
if(NOT commands)
    message(FATAL_ERROR "no commands found in `${VKMORPH} --help`")
endif()

set(page ".TH VKMORPH 1 \"\" \"vkmorph ${VERSION}\" \"User Commands\"\n")
string(APPEND page ".SH NAME\nvkmorph \\- blend-shape morphing renderer on Vulkan\n")
string(APPEND page ".SH SYNOPSIS\n.B vkmorph\n[\\fIOPTIONS\\fR] \\fICOMMAND\\fR [\\fIARGS\\fR]\n")
string(APPEND page ".SH DESCRIPTION\n")
roff_block("${main}" block)
string(APPEND page "${block}")
string(APPEND page ".SH COMMANDS\n")
foreach(command IN LISTS commands)
    help_of(text ${command})
    roff_block("${text}" block)
    string(APPEND page ".SS ${command}\n${block}")
endforeach()
string(APPEND page ".SH EXIT STATUS\n"
    "0 on success; 1 for a runtime failure (no Vulkan device, a device error, an output that "
    "cannot be written); 2 for bad input or usage; 130 or 143 when interrupted by SIGINT or "
    "SIGTERM. \\fBdiff\\fR exits 1 when the images differ beyond its tolerance.\n")
string(APPEND page ".SH SEE ALSO\nREADME.md and docs/USAGE.md in the vkmorph sources.\n")
file(WRITE "${OUTPUT}" "${page}")
