#include "pneumarm/render/row_renderer.hpp"

#include <cmath>

namespace pneumarm::render {

RowRenderer::RowRenderer(const mjModel* m, const sim::ArmLayout& layout, Joint1Map joint1,
                         const std::string& origin, const RendererSettings& view,
                         const FrameTimes& times, std::string controller_name, FrameSink sink)
    : joint1_(std::move(joint1)),
      arm_(m, layout, origin),
      renderer_(m, view, origin),
      data_(m),
      controller_name_(std::move(controller_name)),
      sink_(std::move(sink)),
      sequencer_(times, [this](int frame, const io::LogRow& row) {
        sink_(frame, RenderRow(row));
      }) {}

void RowRenderer::Add(const io::LogRow& row) { sequencer_.Add(row); }

void RowRenderer::Finish() { sequencer_.Finish(); }

const Image& RowRenderer::RenderRow(const io::LogRow& row) {
  mjData* d = data_.get();
  // the true piston position where the log has it (simulation), else the measured one
  arm_.Pose(d, row, joint1_(std::isfinite(row.y_true_m) ? row.y_true_m : row.y_m));
  return renderer_.Render(d, RowOverlay(row, controller_name_),
                          [this, d](mjvScene& scene) { arm_.MoveTransmission(scene, d); });
}

}  // namespace pneumarm::render
