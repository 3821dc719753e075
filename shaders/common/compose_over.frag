#version 330
// Compose the sky over the ground as the Unity port's blend state (SrcAlpha, OneMinusSrcAlpha)
// does; where nothing was drawn the targets hold (0, 0, 0, 0). Shows display values as they are.
uniform sampler2D ground;
uniform sampler2D sky;
in vec2 uv;
out vec4 colorOut;
void main() {
    vec4 g = texture(ground, uv);
    vec4 s = texture(sky, uv);
    colorOut = vec4(s.rgb * s.a + g.rgb * (1.0 - s.a), 1.0);
}
