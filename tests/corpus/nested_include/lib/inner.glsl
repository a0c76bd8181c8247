// Included by outer.glsl.
float half_lambert(vec3 n)
{
	return dot(n, light_direction) * 0.5 + 0.5;
}
