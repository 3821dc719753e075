#version 330
// The 2016 Nau3D port drew the atmosphere with the Unity project's SkyFromSpace, translated as is.
#include "../unity/SkyFromSpace.vert"
