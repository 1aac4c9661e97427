#version 460
/* The shadow pass writes depth alone: nothing to shade. */
void main() {}
