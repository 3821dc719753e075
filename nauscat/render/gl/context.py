"""OpenGL contexts: a standalone EGL context by default (no display needed), a glfw window on request."""
from __future__ import annotations

import os

from ...errors import GLError

EGL_ADVICE = (
    "nauscat renders headless through EGL. On Debian/Ubuntu install the Mesa EGL driver: "
    "'apt-get install libegl1 libgl1 libgl1-mesa-dri libegl-mesa0'. Without a GPU, Mesa's llvmpipe is used "
    "(set LIBGL_ALWAYS_SOFTWARE=1 to force it). In containers, make sure /usr/share/glvnd/egl_vendor.d "
    "lists 50_mesa.json.")


def create_standalone(require: int = 330):
    import moderngl

    try:
        return moderngl.create_standalone_context(backend="egl", require=require)
    except Exception as exc:  # moderngl raises plain Exception with EGL error codes
        raise GLError(f"cannot create an EGL OpenGL {require // 100}.{require % 100 // 10} context: {exc}. "
                      + EGL_ADVICE) from None


class Window:
    """A glfw window with a GL 3.3 core context; orbit the camera by dragging with the left button."""

    def __init__(self, width: int, height: int, title: str):
        try:
            import glfw
        except Exception as exc:  # pragma: no cover - glfw is a dependency
            raise GLError(f"--window needs the glfw package: {exc}") from None
        if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
            raise GLError("--window needs a display (DISPLAY or WAYLAND_DISPLAY is not set); "
                          "render headless without --window, or run under Xvfb")
        self.glfw = glfw
        if not glfw.init():
            raise GLError("glfw could not initialise the window system (is the display reachable?)")
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        self.handle = glfw.create_window(width, height, title, None, None)
        if not self.handle:
            glfw.terminate()
            raise GLError("glfw could not create an OpenGL 3.3 core window")
        glfw.make_context_current(self.handle)
        import moderngl

        self.ctx = moderngl.create_context(require=330)
        self.drag_from: tuple[float, float] | None = None
        self.orbit_delta = [0.0, 0.0]
        self.sun_delta = 0.0
        glfw.set_mouse_button_callback(self.handle, self._on_button)
        glfw.set_cursor_pos_callback(self.handle, self._on_move)
        glfw.set_key_callback(self.handle, self._on_key)

    def _on_key(self, _win, key, _scancode, action, _mods):
        """Up/Down (or W/S) raise and lower the sun by one degree per press or repeat."""
        if action in (self.glfw.PRESS, self.glfw.REPEAT):
            if key in (self.glfw.KEY_UP, self.glfw.KEY_W):
                self.sun_delta += 1.0
            elif key in (self.glfw.KEY_DOWN, self.glfw.KEY_S):
                self.sun_delta -= 1.0
            elif key == self.glfw.KEY_ESCAPE:
                self.glfw.set_window_should_close(self.handle, True)

    def take_sun(self) -> float:
        delta, self.sun_delta = self.sun_delta, 0.0
        return delta

    def _on_button(self, _win, button, action, _mods):
        if button == self.glfw.MOUSE_BUTTON_LEFT:
            self.drag_from = self.glfw.get_cursor_pos(self.handle) if action == self.glfw.PRESS else None

    def _on_move(self, _win, x, y):
        if self.drag_from is not None:
            self.orbit_delta[0] += (x - self.drag_from[0]) * 0.01
            self.orbit_delta[1] += (y - self.drag_from[1]) * 0.01
            self.drag_from = (x, y)

    def take_orbit(self) -> tuple[float, float]:
        dx, dy = self.orbit_delta
        self.orbit_delta = [0.0, 0.0]
        return dx, dy

    def should_close(self) -> bool:
        return bool(self.glfw.window_should_close(self.handle))

    def swap(self) -> None:
        self.glfw.swap_buffers(self.handle)
        self.glfw.poll_events()

    def close(self) -> None:
        self.glfw.destroy_window(self.handle)
        self.glfw.terminate()


def egl_devices() -> list[str]:
    """Names of the EGL devices visible through glcontext, or an explanation."""
    try:
        import moderngl
    except Exception as exc:
        return [f"(moderngl unavailable: {exc})"]
    out = []

    for index in range(8):
        try:
            ctx = moderngl.create_standalone_context(backend="egl", device_index=index)
        except Exception:
            break
        out.append(f"device {index}: {ctx.info['GL_RENDERER']}")
        ctx.release()
    return out
