#include "scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace snowfx {

// Scale, then rotate about X, Y, Z (in that order), then translate.
glm::mat4 TransformDesc::matrix() const {
    glm::dmat4 m(1.0);
    m = glm::translate(m, translate);
    m = glm::rotate(m, rotate.z, glm::dvec3(0, 0, 1));
    m = glm::rotate(m, rotate.y, glm::dvec3(0, 1, 0));
    m = glm::rotate(m, rotate.x, glm::dvec3(1, 0, 0));
    m = glm::scale(m, scale);
    return glm::mat4(m);
}

}  // namespace snowfx
