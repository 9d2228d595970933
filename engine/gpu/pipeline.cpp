#include "gpu/pipeline.h"

#include <chrono>

#include "gpu/vk_check.h"

namespace sl {

namespace {
struct Specialization {
  std::vector<VkSpecializationMapEntry> entries;
  std::vector<std::uint32_t> data;
  VkSpecializationInfo info{};
};

void fill(Specialization &s, const std::vector<SpecConstant> &constants) {
  for (const SpecConstant &k : constants) {
    s.entries.push_back(
        {.constantID = k.id, .offset = std::uint32_t(4 * s.data.size()), .size = 4});
    s.data.push_back(k.value);
  }
  s.info = {.mapEntryCount = std::uint32_t(s.entries.size()),
            .pMapEntries = s.entries.data(),
            .dataSize = s.data.size() * 4,
            .pData = s.data.data()};
}
struct Feedback {
  VkPipelineCreationFeedback pipeline{};
  VkPipelineCreationFeedbackCreateInfo info{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_CREATION_FEEDBACK_CREATE_INFO,
      .pPipelineCreationFeedback = &pipeline};
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  void report(PipelineFeedback *out) const {
    if (!out) return;
    const bool valid = pipeline.flags & VK_PIPELINE_CREATION_FEEDBACK_VALID_BIT;
    out->milliseconds =
        valid && pipeline.duration > 0
            ? double(pipeline.duration) * 1e-6
            : std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count();
    out->cacheHit = valid && (pipeline.flags &
                              VK_PIPELINE_CREATION_FEEDBACK_APPLICATION_PIPELINE_CACHE_HIT_BIT);
  }
};

// Binding 0 and the attributes the description asks for. Holds what its `info` points to: not
// copyable.
struct VertexInput {
  VkVertexInputBindingDescription binding{};
  std::vector<VkVertexInputAttributeDescription> attributes;
  VkPipelineVertexInputStateCreateInfo info{};

  explicit VertexInput(const GraphicsPipelineDesc &desc) {
    binding = {
        .binding = 0, .stride = desc.vertexLayout.stride, .inputRate = VK_VERTEX_INPUT_RATE_VERTEX};
    if (desc.vertexInputs & kVertexPosition)
      attributes.push_back({0, 0, VK_FORMAT_R32G32B32_SFLOAT, desc.vertexLayout.position});
    if (desc.vertexInputs & kVertexNormal)
      attributes.push_back({1, 0, VK_FORMAT_R32G32B32_SFLOAT, desc.vertexLayout.normal});
    if (desc.vertexInputs & kVertexUv)
      attributes.push_back({2, 0, VK_FORMAT_R32G32_SFLOAT, desc.vertexLayout.uv});
    info = {.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO,
            .vertexBindingDescriptionCount = attributes.empty() ? 0u : 1u,
            .pVertexBindingDescriptions = &binding,
            .vertexAttributeDescriptionCount = std::uint32_t(attributes.size()),
            .pVertexAttributeDescriptions = attributes.data()};
  }
  VertexInput(const VertexInput &) = delete;
  VertexInput &operator=(const VertexInput &) = delete;
};

// No blending; one colour attachment, or none for a depth-only pipeline (colorFormat UNDEFINED:
// the shadow pass). Holds what its `info` points to: not copyable.
struct ColorBlend {
  VkPipelineColorBlendAttachmentState attachment{};
  VkPipelineColorBlendStateCreateInfo info{};

  explicit ColorBlend(const GraphicsPipelineDesc &desc) {
    attachment = {.blendEnable = VK_FALSE,
                  .colorWriteMask = desc.colorWrite
                                        ? VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                              VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT
                                        : VkColorComponentFlags(0)};
    info = {.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO,
            .attachmentCount = desc.colorFormat == VK_FORMAT_UNDEFINED ? 0u : 1u,
            .pAttachments = &attachment};
  }
  ColorBlend(const ColorBlend &) = delete;
  ColorBlend &operator=(const ColorBlend &) = delete;
};

} // namespace

VkPipelineLayout createPipelineLayout(const GpuContext &c,
                                      const std::vector<VkDescriptorSetLayout> &setLayouts,
                                      std::uint32_t pushConstantBytes) {
  const VkPushConstantRange range{
      .stageFlags = VK_SHADER_STAGE_ALL, .offset = 0, .size = pushConstantBytes};
  const VkPipelineLayoutCreateInfo info{.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO,
                                        .setLayoutCount = std::uint32_t(setLayouts.size()),
                                        .pSetLayouts = setLayouts.data(),
                                        .pushConstantRangeCount = pushConstantBytes ? 1u : 0u,
                                        .pPushConstantRanges = &range};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(c.device, &info, nullptr, &layout));
  return layout;
}

VkPipeline createGraphicsPipeline(const GpuContext &c, const GraphicsPipelineDesc &desc,
                                  VkPipelineCache cache, PipelineFeedback *feedback) {
  Specialization spec;
  fill(spec, desc.specialization);
  const VkPipelineShaderStageCreateInfo stages[] = {
      {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
       .stage = VK_SHADER_STAGE_VERTEX_BIT,
       .module = desc.vertexShader,
       .pName = "main",
       .pSpecializationInfo = &spec.info},
      {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
       .stage = VK_SHADER_STAGE_FRAGMENT_BIT,
       .module = desc.fragmentShader,
       .pName = "main",
       .pSpecializationInfo = &spec.info}};

  const VertexInput vertexInput(desc);
  const VkPipelineInputAssemblyStateCreateInfo inputAssembly{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO,
      .topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST};
  const VkPipelineViewportStateCreateInfo viewport{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO,
      .viewportCount = 1,
      .scissorCount = 1};
  const VkPipelineRasterizationStateCreateInfo raster{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
      .polygonMode = VK_POLYGON_MODE_FILL,
      .cullMode = desc.cullMode,
      .frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE, // dynamic; flipped per mirrored object
      .lineWidth = 1.0f};
  const VkPipelineMultisampleStateCreateInfo multisample{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
      .rasterizationSamples = desc.samples};
  const VkPipelineDepthStencilStateCreateInfo depth{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO,
      .depthTestEnable = VK_TRUE,
      .depthWriteEnable = desc.depthWrite ? VK_TRUE : VK_FALSE,
      .depthCompareOp = desc.depthCompare};
  const ColorBlend blend(desc);
  const std::uint32_t colorAttachments = blend.info.attachmentCount;
  const VkDynamicState dynamicStates[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                          VK_DYNAMIC_STATE_FRONT_FACE};
  const VkPipelineDynamicStateCreateInfo dynamic{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO,
      .dynamicStateCount = 3,
      .pDynamicStates = dynamicStates};
  Feedback fb;
  const VkPipelineRenderingCreateInfo rendering{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO,
      .pNext = &fb.info,
      .colorAttachmentCount = colorAttachments,
      .pColorAttachmentFormats = &desc.colorFormat,
      .depthAttachmentFormat = desc.depthFormat};
  const VkGraphicsPipelineCreateInfo info{.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO,
                                          .pNext = &rendering,
                                          .stageCount = desc.fragmentShader ? 2u : 1u,
                                          .pStages = stages,
                                          .pVertexInputState = &vertexInput.info,
                                          .pInputAssemblyState = &inputAssembly,
                                          .pViewportState = &viewport,
                                          .pRasterizationState = &raster,
                                          .pMultisampleState = &multisample,
                                          .pDepthStencilState = &depth,
                                          .pColorBlendState = &blend.info,
                                          .pDynamicState = &dynamic,
                                          .layout = desc.layout};
  VkPipeline pipeline;
  VK_CHECK(vkCreateGraphicsPipelines(c.device, cache, 1, &info, nullptr, &pipeline));
  fb.report(feedback);
  return pipeline;
}

VkPipeline createComputePipeline(const GpuContext &c, VkShaderModule shader,
                                 VkPipelineLayout layout,
                                 const std::vector<SpecConstant> &specialization,
                                 VkPipelineCache cache, PipelineFeedback *feedback) {
  Specialization spec;
  fill(spec, specialization);
  Feedback fb;
  const VkComputePipelineCreateInfo info{
      .sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO,
      .pNext = &fb.info,
      .stage = {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                .stage = VK_SHADER_STAGE_COMPUTE_BIT,
                .module = shader,
                .pName = "main",
                .pSpecializationInfo = &spec.info},
      .layout = layout};
  VkPipeline pipeline;
  VK_CHECK(vkCreateComputePipelines(c.device, cache, 1, &info, nullptr, &pipeline));
  fb.report(feedback);
  return pipeline;
}

} // namespace sl
