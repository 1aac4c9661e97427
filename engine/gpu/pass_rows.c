/* A frame's composite in a band of rows (nacre_frame_desc row_first, row_count), as pass_band.c
 * does for the light-map passes: the camera passes' render area and scissor are the band's rows
 * (the draws are the whole ones; a clear covers the render area alone), the colour's layout is
 * kept instead of discarded, and the compute composite's dispatch is the band's workgroup rows. Bands start on the composite's workgroup
 * rows, so every pixel is computed exactly as in the whole frame. */
#include "renderer.h"

nacre_result nacre_rows_set(nacre_renderer *r, const nacre_frame_desc *frame, nacre_error *err)
{
    uint32_t first = frame ? frame->row_first : 0, count = frame ? frame->row_count : 0, h = r->draw_h;
    if (count == 0 && first != 0)
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "row_first %u without a row_count", first);
    if (count && (first >= h || count > h - first))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT, "rows %u..%u are outside the %u rows drawn", first,
                         first + count - 1, h);
    if (count && (first % NACRE_FRAME_ROW_ALIGN || (count % NACRE_FRAME_ROW_ALIGN && first + count != h)))
        return NACRE_ERR(err, NACRE_ERROR_INVALID_ARGUMENT,
                         "rows %u+%u: a band starts on a multiple of %d rows and spans one unless it ends at row %u",
                         first, count, NACRE_FRAME_ROW_ALIGN, h);
    r->row_y0 = first, r->row_n = count ? count : h;
    r->rows_band = r->row_n < h;
    return NACRE_OK;
}

VkRect2D nacre_rows_area(const nacre_renderer *r) { return (VkRect2D){{0, (int32_t)r->row_y0}, {r->draw_w, r->row_n}}; }

/* The compute path's colour is a storage image the objects' composites write only where they
 * cover: its band rows are cleared by an empty render pass over the band (a clear of the whole
 * image would lose the other rows). */
void nacre_rows_clear_color(nacre_renderer *r)
{
    VkCommandBuffer cmd = r->rec;
    const VkImageLayout G = VK_IMAGE_LAYOUT_GENERAL;
    nacre_barrier_image(cmd, r->color.image, VK_IMAGE_ASPECT_COLOR_BIT, r->has_frame ? G : VK_IMAGE_LAYOUT_UNDEFINED, G,
                        VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, 0, 1);
    VkRenderingAttachmentInfo att = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO, .imageView = r->color.view,
                                     .imageLayout = G, .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR,
                                     .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
    VkRenderingInfo ri = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO, .renderArea = nacre_rows_area(r), .layerCount = 1,
                          .colorAttachmentCount = 1, .pColorAttachments = &att};
    vkCmdBeginRendering(cmd, &ri);
    vkCmdEndRendering(cmd);
    nacre_barrier_image(cmd, r->color.image, VK_IMAGE_ASPECT_COLOR_BIT, G, G,
                        VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, 0, 1);
}
