// shaderlab: Shadertoy's main, after a shader's code: mainImage at every pixel's centre.
void main()
{
	vec4 colour = vec4(0.0, 0.0, 0.0, 1.0);
	mainImage(colour, gl_FragCoord.xy);
	// Shadertoy shows the colour opaque. The test reads the last iChannelResolution element, so
	// the driver keeps all four (it trims an array to the last element read) and shaderlab sets
	// them whichever the shader reads; a resolution is never negative, so alpha is always 1.
	shaderlab_fragColor = vec4(colour.rgb, iChannelResolution[3].z < 0.0 ? 0.0 : 1.0);
}
