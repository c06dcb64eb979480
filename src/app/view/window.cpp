#include "app/view/window.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace morph::app::view {

namespace {

// GLFW reports errors through a callback; the last one explains a failed call.
std::string gLastGlfwError;

void recordGlfwError(int code, const char* description) {
    (void)code;
    gLastGlfwError = description ? description : "unknown GLFW error";
}

constexpr const char* kHeadlessHint =
    "; `vkmorph render` draws the same frames headless, without a display";

}  // namespace

std::unique_ptr<Window> Window::open(uint32_t width, uint32_t height, const std::string& title,
                                     std::string* error) {
    glfwSetErrorCallback(recordGlfwError);
    if (glfwInit() != GLFW_TRUE) {
        *error = "no window can be opened (" + gLastGlfwError + ")" + kHeadlessHint;
        return nullptr;
    }
    std::unique_ptr<Window> window(new Window());
    if (glfwVulkanSupported() != GLFW_TRUE) {
        *error = "no window can be opened: GLFW finds no Vulkan loader with surface support" +
                 std::string(kHeadlessHint);
        return nullptr;
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window->mWindow = glfwCreateWindow(static_cast<int>(width), static_cast<int>(height),
                                       title.c_str(), nullptr, nullptr);
    if (window->mWindow == nullptr) {
        *error = "no window can be opened (" + gLastGlfwError + ")" + kHeadlessHint;
        return nullptr;
    }
    return window;
}

Window::~Window() {
    if (mWindow != nullptr) {
        glfwDestroyWindow(mWindow);
    }
    glfwTerminate();
}

std::vector<std::string> Window::requiredInstanceExtensions() const {
    uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    return std::vector<std::string>(names, names + count);
}

VkResult Window::createSurface(VkInstance instance, VkSurfaceKHR* surface) const {
    return glfwCreateWindowSurface(instance, mWindow, nullptr, surface);
}

VkExtent2D Window::framebufferSize() const {
    if (mScriptMinimized || glfwGetWindowAttrib(mWindow, GLFW_ICONIFIED) == GLFW_TRUE) {
        return {0, 0};
    }
    int width = 0;
    int height = 0;
    glfwGetFramebufferSize(mWindow, &width, &height);
    return {static_cast<uint32_t>(width), static_cast<uint32_t>(height)};
}

bool Window::closeRequested() const {
    return glfwWindowShouldClose(mWindow) == GLFW_TRUE;
}

void Window::resize(uint32_t width, uint32_t height) {
    glfwSetWindowSize(mWindow, static_cast<int>(width), static_cast<int>(height));
}

void Window::setMinimized(bool minimized) {
    mScriptMinimized = minimized;
    if (minimized) {
        glfwIconifyWindow(mWindow);
    } else {
        glfwRestoreWindow(mWindow);
    }
}

void Window::setTitle(const std::string& title) {
    glfwSetWindowTitle(mWindow, title.c_str());
}

}  // namespace morph::app::view
