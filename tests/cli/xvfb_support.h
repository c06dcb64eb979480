// An X server for tests of `vkmorph view`: Xvfb, started on a free display by the test itself
// (-displayfd reports the number it took) and stopped by its pid when the suite ends. Without
// Xvfb the tests skip with the reason, except in CI (CI or VKMORPH_REQUIRE_GPU=1 set), where a
// missing Xvfb is a failure.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "gpu/gpu_test_support.h"

namespace morph::test {

inline bool inContinuousIntegration() {
    const char* ci = std::getenv("CI");
    return gpuRequired() ||
           (ci != nullptr && *ci != '\0' && std::string(ci) != "0" && std::string(ci) != "false");
}

class XvfbServer {
public:
    // Starts Xvfb; nullptr with *reason when it is not installed or does not come up.
    static std::unique_ptr<XvfbServer> start(std::string* reason) {
        int pipeFds[2];
        if (pipe(pipeFds) != 0) {
            *reason = "pipe() failed";
            return nullptr;
        }
        const pid_t pid = fork();
        if (pid < 0) {
            *reason = "fork() failed";
            return nullptr;
        }
        if (pid == 0) {
            close(pipeFds[0]);
            const std::string fd = std::to_string(pipeFds[1]);
            // Silence the server's own chatter; the test reports what matters.
            freopen("/dev/null", "w", stderr);
            execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x1024x24",
                   "-nolisten", "tcp", "-noreset", static_cast<char*>(nullptr));
            _exit(127);
        }
        close(pipeFds[1]);
        std::string number;
        char c = 0;
        while (read(pipeFds[0], &c, 1) == 1 && c != '\n') {
            number += c;
        }
        close(pipeFds[0]);
        std::unique_ptr<XvfbServer> server(new XvfbServer(pid));
        if (number.empty()) {
            *reason = "Xvfb did not start (is the xvfb package installed?)";
            return nullptr;
        }
        server->mDisplay = ":" + number;
        return server;
    }

    ~XvfbServer() {
        kill(mPid, SIGTERM);
        int status = 0;
        waitpid(mPid, &status, 0);
    }
    XvfbServer(const XvfbServer&) = delete;
    XvfbServer& operator=(const XvfbServer&) = delete;

    const std::string& display() const { return mDisplay; }

private:
    explicit XvfbServer(pid_t pid) : mPid(pid) {}
    pid_t mPid;
    std::string mDisplay;
};

}  // namespace morph::test
