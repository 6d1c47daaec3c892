// Placements of a test set-up built facing +y: facing each of the six axis
// directions (its faces then lie in coordinate planes, where a hit's error
// bound is zero along one axis), and turned obliquely and moved by `away` (named `label`).
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <string>
#include <utility>
#include <vector>

namespace snowfx::test {

inline std::vector<std::pair<std::string, glm::mat4>> axis_placements(const glm::vec3& away, const std::string& label) {
    const glm::mat4 I(1);
    const float q = glm::half_pi<float>();
    return {{"+y", I},
            {"-y", glm::rotate(I, 2 * q, glm::vec3(1, 0, 0))},
            {"+x", glm::rotate(I, -q, glm::vec3(0, 0, 1))},
            {"-x", glm::rotate(I, q, glm::vec3(0, 0, 1))},
            {"+z", glm::rotate(I, q, glm::vec3(1, 0, 0))},
            {"-z", glm::rotate(I, -q, glm::vec3(1, 0, 0))},
            {label,
             glm::translate(I, away) * glm::rotate(I, 0.7f, glm::normalize(glm::vec3(1, 2, 3)))}};
}

}  // namespace snowfx::test
