// Loads the installed arm model and prints its equivalent mass at the paper's
// maximum-inertia pose, by MuJoCo and by the Steiner law; exits 0 if both are 180.5 kg.
#include <cmath>
#include <cstdio>
#include <string>

#include "pneumarm/sim/arm_layout.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/steiner_from_model.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 1;
  const std::string file = argv[1];
  const pneumarm::sim::Model model = pneumarm::sim::Model::LoadXml(file);
  const pneumarm::sim::ArmLayout layout = pneumarm::sim::ReadArmLayout(model.get(), file);
  pneumarm::sim::Data data(model.get());
  pneumarm::sim::ComputeInertiaAt(model.get(), data.get(), layout, {0.0, 0.0, 0.3, 0.1185, 0.0});
  const double mujoco = pneumarm::sim::MujocoEquivalentMass(model.get(), data.get(), layout);
  const double steiner = pneumarm::inertia::SteinerEquivalentMass(
      pneumarm::sim::SteinerParamsFromModel(model.get(), layout, file), 0.3, 0.1185).total_kg;
  std::printf("m_E: MuJoCo %.3f kg, Steiner %.3f kg\n", mujoco, steiner);
  return std::abs(mujoco - 180.5) < 0.2 && std::abs(steiner - 180.5) < 0.2 ? 0 : 1;
}
