// baffled.geo — cylindrical tank with an annular baffle (ukiyane tank shape).
//
// Liquid volume only, in m, z up, still level z = 0:
//   cylinder of radius 0.5 from z = -0.6 to z = 0, minus a solid annular baffle
//   ring attached to the wall: inner radius 0.35, thickness 0.02, mid-plane at
//   z = -0.2 (from z = -0.21 to z = -0.19).
// Exact volume: pi R^2 (0.6) - pi (R^2 - Ri^2) (0.02) = 0.46322783 m^3.
// Physical surfaces: "surface" (z = 0), "bottom" (z = -0.6), "wall" (the tank
// wall and all faces of the baffle).
// ukiyane-mesh replaces the mesh sizes below with the scene's mesh.size.
SetFactory("OpenCASCADE");

R = 0.5;      // m, tank radius
D = 0.6;      // m, liquid depth
Ri = 0.35;    // m, inner radius of the baffle
T = 0.02;     // m, baffle thickness
Zb = -0.2;    // m, baffle mid-plane
eps = 1e-4;   // m, bounding-box tolerance for picking faces

Cylinder(1) = {0, 0, -D, 0, 0, D, R};
// The ring's cutting tool reaches past the wall so that no faces coincide.
Cylinder(2) = {0, 0, Zb - T / 2, 0, 0, T, R + 0.1};
Cylinder(3) = {0, 0, Zb - T / 2, 0, 0, T, Ri};
BooleanDifference(4) = { Volume{2}; Delete; }{ Volume{3}; Delete; };
BooleanDifference(5) = { Volume{1}; Delete; }{ Volume{4}; Delete; };

top() = Surface In BoundingBox{-R - eps, -R - eps, -eps, R + eps, R + eps, eps};
bot() = Surface In BoundingBox{-R - eps, -R - eps, -D - eps, R + eps, R + eps, -D + eps};
wall() = Surface{:};
wall() -= top();
wall() -= bot();

Physical Surface("surface") = top();
Physical Surface("bottom") = bot();
Physical Surface("wall") = wall();
Physical Volume("liquid") = {5};

Mesh.CharacteristicLengthMax = 0.06;
Mesh.Algorithm = 6;
