#pragma once
// What a COLLADA (.dae) file must satisfy before assimp reads it: the limits assimp 5.2 does not check.

#include <string>

namespace vsrrt {

/// True when `path` names a COLLADA file (extension .dae, any case) or `text` starts like one.
bool LooksLikeCollada(const std::string& path, const std::string& text);

/// Checks the COLLADA document `text` (the file `path`) for the inputs that make assimp 5.2's reader run
/// out of memory instead of failing:
/// - an index list (<p>, <vcount>, <v>, <h>) holding anything but integers: its loop stalls on the first
///   other character and appends zeros until memory runs out (a 1 KB file took 12 GB and 21 s; a fuzz
///   finding);
/// - a declared size the file cannot hold, reserved before the values are read: a `count`, `stride`,
///   `offset` or `set` attribute larger than the file, or a primitive (<triangles>, <polylist>, ...) whose
///   `count` times its vertices and interleaved inputs exceeds what the file can hold;
/// - a <triangles>, <polylist> or <polygons> whose <p> lists do not hold its `count` of primitives (assimp
///   asserts it and aborts the process; a fuzz finding);
/// - an <accessor> that reads past the end of its array (by the array's declared `count`; one without a
///   `count` is empty): assimp reads it unchecked, a null read for an empty array (a fuzz finding).
/// @throws vsrrt::Error "mesh file 'F' line L: ..." naming the element and the attribute.
void CheckColladaLimits(const std::string& text, const std::string& path);

}  // namespace vsrrt
