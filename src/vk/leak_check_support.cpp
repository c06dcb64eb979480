#include "vk/leak_check_support.h"

#if defined(VKMORPH_ADDRESS_SANITIZED)
#include <dlfcn.h>
#include <link.h>

#include <string>
#include <vector>
#endif

namespace morph::vk {

#if defined(VKMORPH_ADDRESS_SANITIZED)

void keepLoadedLibrariesForLeakReports() {
    // The names are collected first and opened after: dlopen inside dl_iterate_phdr's callback
    // would take the loader lock the iteration already holds.
    std::vector<std::string> names;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* data) {
            if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0') {
                static_cast<std::vector<std::string>*>(data)->emplace_back(info->dlpi_name);
            }
            return 0;
        },
        &names);
    for (const std::string& name : names) {
        // RTLD_NOLOAD: only libraries already mapped; RTLD_NODELETE: never unmap them. The
        // handle is dropped on purpose, since closing it would undo nothing anyway.
        (void)dlopen(name.c_str(), RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
    }
}

#else

void keepLoadedLibrariesForLeakReports() {}

#endif

}  // namespace morph::vk
