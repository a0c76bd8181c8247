// shaderlab/lighting.glsl: the Phong reflection model and tangent-space normal mapping.
//
// Include it from any shader by the name "shaderlab/lighting.glsl" (shaderlab finds it in its
// built-in library; the directive's spelling is kept out of this comment because moderngl expands
// it even inside comments). Every vector is in one space, the caller's choice (world space in the
// built-in programs), and n, L, V are unit vectors: n the surface normal, L towards the light,
// V towards the camera.

// Lambert's cosine term: max(n.L, 0).
float lambert(vec3 n, vec3 L)
{
	return max(dot(n, L), 0.0);
}

// Phong's specular term: max(reflect(-L, n).V, 0)^shininess.
float phong_specular(vec3 n, vec3 L, vec3 V, float shininess)
{
	return pow(max(dot(reflect(-L, n), V), 0.0), shininess);
}

// The whole Phong model: emissive + ambient + kd * max(n.L, 0) + ks * max(reflect(-L, n).V, 0)^shininess.
vec3 phong(vec3 emissive, vec3 ambient, vec3 kd, vec3 ks, float shininess, vec3 n, vec3 L, vec3 V)
{
	return emissive + ambient
	     + kd * lambert(n, L)
	     + ks * phong_specular(n, L, V, shininess);
}

// A normal map's texel (rgb in [0, 1]) as a tangent-space normal (xyz in [-1, 1]).
vec3 decode_normal(vec3 rgb)
{
	return rgb * 2.0 - 1.0;
}

// The TBN basis: columns tangent, binormal, normal. It takes a tangent-space vector into the space
// the three are given in; tangent and binormal are normalized here, the normal must be already.
mat3 tbn_basis(vec3 tangent, vec3 binormal, vec3 unit_normal)
{
	return mat3(normalize(tangent), normalize(binormal), unit_normal);
}
