#pragma once
// Second formulation of the snake robot's dynamics, used as the test oracle of SnakeModel:
// the Newton-Euler balances of every link (model-notes §1),
//   m Ẍ = Dᵀh_x + f_x ,  m Ÿ = Dᵀh_y + f_y ,  J θ̈ = Dᵀu − l S_θ Aᵀh_x + l C_θ Aᵀh_y + τ ,
// with the joint forces eliminated (Aᵀh = K(mẌ − f)) and n m p̈ = eᵀf, solved as one
// (n+2)×(n+2) linear system in z = [θ̈; p̈]. Drag is written in the paper's matrix form
// (eq. 6-7), not in the tangential/normal form of SnakeModel, so the two share no code
// beyond the parameters. It allocates freely: it is a reference, not a production path.

#include <Eigen/Dense>

#include "models/snake_params.hpp"

namespace eelab {

// [θ̈; p̈] for state x = [θ; p; θ̇; ṗ] and joint torques u.
Eigen::VectorXd newton_euler_accelerations(const SnakeParams& params, const Eigen::VectorXd& x,
                                           const Eigen::VectorXd& u);

}  // namespace eelab
