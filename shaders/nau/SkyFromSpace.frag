#version 330
// The 2016 Nau3D port's sky fragment: the Unity project's, translated as is.
#include "../unity/SkyFromSpace.frag"
