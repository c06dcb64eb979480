// The GLFW window, kept thin: opening it (or saying in one line why no window can be opened),
// what Vulkan needs from it, and its size. Input goes through Dear ImGui's GLFW backend.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

struct GLFWwindow;

namespace morph::app::view {

class Window {
public:
    // Initializes GLFW and opens a window of the given size without a client API (Vulkan
    // draws). On failure returns nullptr with *error set to one line.
    static std::unique_ptr<Window> open(uint32_t width, uint32_t height, const std::string& title,
                                        std::string* error);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const { return mWindow; }
    // The instance extensions the window system needs for a surface (VK_KHR_surface and the
    // platform's own).
    std::vector<std::string> requiredInstanceExtensions() const;
    VkResult createSurface(VkInstance instance, VkSurfaceKHR* surface) const;

    // The framebuffer's size in pixels; 0 x 0 while the window is minimized (by the window
    // manager, or by a script standing in for one: see setMinimized).
    VkExtent2D framebufferSize() const;
    bool closeRequested() const;
    void resize(uint32_t width, uint32_t height);
    // Iconifies or restores the window. Without a window manager (Xvfb in tests) iconifying
    // changes nothing on the X server, so the window also counts itself as minimized until
    // restored: the renderer sees the zero-size framebuffer either way.
    void setMinimized(bool minimized);
    void setTitle(const std::string& title);

private:
    Window() = default;
    GLFWwindow* mWindow = nullptr;
    bool mScriptMinimized = false;
};

}  // namespace morph::app::view
