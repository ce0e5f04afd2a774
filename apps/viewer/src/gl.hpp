#pragma once
// The one place the viewer includes the OpenGL loader and GLFW (in that order).
#include <glad/gl.h>
// GLAD must come first.
#include <GLFW/glfw3.h>
