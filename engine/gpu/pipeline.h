#pragma once
// Every pipeline is built from one plain description and one function (after niagara):
// dynamic rendering, dynamic viewport, scissor and front face, specialization constants for the
// small switches (light counts per type).
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace sl {

struct SpecConstant {
  std::uint32_t id;
  std::uint32_t value;
};

// Vertex inputs, all from binding 0 laid out as VertexLayout says; none for shaders that pull
// their vertices from storage buffers.
enum VertexInputBits : std::uint32_t {
  kVertexPosition = 1u << 0, // location 0, vec3
  kVertexNormal = 1u << 1,   // location 1, vec3
  kVertexUv = 1u << 2,       // location 2, vec2
};

// Where the inputs sit in one vertex of binding 0, in bytes (the renderer's is sl::Vertex's).
struct VertexLayout {
  std::uint32_t stride = 0;
  std::uint32_t position = 0;
  std::uint32_t normal = 0;
  std::uint32_t uv = 0;
};

struct GraphicsPipelineDesc {
  VkShaderModule vertexShader = VK_NULL_HANDLE;
  VkShaderModule fragmentShader = VK_NULL_HANDLE;
  std::vector<SpecConstant> specialization; // given to both stages
  VkPipelineLayout layout = VK_NULL_HANDLE;
  std::uint32_t vertexInputs = kVertexPosition | kVertexNormal;
  VertexLayout vertexLayout; // required when vertexInputs is not 0
  VkFormat colorFormat = VK_FORMAT_R32G32B32A32_SFLOAT; // UNDEFINED: depth only
  VkFormat depthFormat = VK_FORMAT_D32_SFLOAT;
  VkCullModeFlags cullMode = VK_CULL_MODE_BACK_BIT;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
  bool depthWrite = true;
  bool colorWrite = true; // false: colour write mask 0 (an attachment bound but never written)
};

// What the driver reports about a creation (pipeline creation feedback, core in Vulkan 1.3).
struct PipelineFeedback {
  double milliseconds = 0; // the driver's own duration, or wall time where it gives none
  bool cacheHit = false;   // created from the pipeline cache without compiling
};

VkPipeline createGraphicsPipeline(const GpuContext &c, const GraphicsPipelineDesc &desc,
                                  VkPipelineCache cache, PipelineFeedback *feedback = nullptr);

VkPipeline createComputePipeline(const GpuContext &c, VkShaderModule shader,
                                 VkPipelineLayout layout,
                                 const std::vector<SpecConstant> &specialization,
                                 VkPipelineCache cache, PipelineFeedback *feedback = nullptr);

// Set i of the layout is setLayouts[i]; one push-constant range for every stage.
VkPipelineLayout createPipelineLayout(const GpuContext &c,
                                      const std::vector<VkDescriptorSetLayout> &setLayouts,
                                      std::uint32_t pushConstantBytes);

} // namespace sl
