// An L-shaped bracket with three cylindrical through-holes (two in the base, one in the
// upright): a closed CAD part of genus 3 for the hole-detection listing.
$fn = 48;
difference() {
  union() {
    cube([60, 40, 6]);                 // base plate
    cube([6, 40, 40]);                 // upright
  }
  translate([25, 20, -1]) cylinder(r = 5, h = 8);
  translate([45, 20, -1]) cylinder(r = 5, h = 8);
  translate([-1, 20, 24]) rotate([0, 90, 0]) cylinder(r = 6, h = 8);
}
