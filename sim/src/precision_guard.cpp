// Link-time guard against mixing Bullet precisions (bullet-fcl-notes.md section 1): Debian ships
// float and double builds side by side, and float headers against the -float64 libraries (or the
// reverse) usually link silently and crash at run time. btRigidBody::setDamping is out of line
// and takes btScalar, so taking its address forces the linker to find the symbol of OUR precision:
// a mismatch fails with "undefined reference to btRigidBody::setDamping(float, float)".
#include <btBulletDynamicsCommon.h>

#ifndef BT_USE_DOUBLE_PRECISION
#error "fingerbench's sim needs double-precision Bullet (PkgConfig::BULLET from bullet-float64)"
#endif

namespace fingerbench::sim {

using SetDamping = void (btRigidBody::*)(btScalar, btScalar);
// Referenced from World's translation unit through this function, so the guard cannot be
// discarded from a static library.
SetDamping bullet_precision_guard() { return &btRigidBody::setDamping; }

}  // namespace fingerbench::sim
