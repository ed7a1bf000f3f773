// conical-bottom.geo — cylindrical tank with a conical bottom (ukiyane tank shape).
//
// Liquid volume only, in m, z up, still level z = 0:
//   cylinder of radius 0.5 from z = -0.5 to z = 0, and below it a cone from the
//   rim at z = -0.5 down to its apex on the axis at z = -0.6.
// Exact volume: pi R^2 (0.5) + pi R^2 (0.1) / 3 = 0.41887902 m^3 (R = 0.5).
// Physical surfaces: "surface" (z = 0), "bottom" (the cone), "wall" (the rest).
// ukiyane-mesh replaces the mesh sizes below with the scene's mesh.size.
SetFactory("OpenCASCADE");

R = 0.5;      // m, tank radius
H = 0.5;      // m, depth of the cylindrical part
C = 0.1;      // m, height of the cone below it
eps = 1e-4;   // m, bounding-box tolerance for picking faces

Cylinder(1) = {0, 0, -H, 0, 0, H, R};
Cone(2) = {0, 0, -H, 0, 0, -C, R, 0};
BooleanUnion(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };

top() = Surface In BoundingBox{-R - eps, -R - eps, -eps, R + eps, R + eps, eps};
bot() = Surface In BoundingBox{-R - eps, -R - eps, -H - C - eps, R + eps, R + eps, -H + eps};
wall() = Surface{:};
wall() -= top();
wall() -= bot();

Physical Surface("surface") = top();
Physical Surface("bottom") = bot();
Physical Surface("wall") = wall();
Physical Volume("liquid") = {3};

Mesh.CharacteristicLengthMax = 0.06;
Mesh.Algorithm = 6;
