// A smooth, mango-like closed body (genus 0) for the smoothing and remeshing listings: the
// hull of three spheres, triangulated the way CAD exports are (long thin triangles).
$fn = 40;
hull() {
  translate([0, 0, 0]) sphere(r = 10);
  translate([14, 2, 1]) sphere(r = 7);
  translate([-8, -3, 2]) sphere(r = 6);
}
