/* The C side of test_cxx_header: struct sizes as C sees them. */
#include "nacre/nacre.h"

size_t nacre_c_sizes(int which);

size_t nacre_c_sizes(int which)
{
    const size_t c[] = {sizeof(nacre_material), sizeof(nacre_layer), sizeof(nacre_mesh), sizeof(nacre_vertex),
                        sizeof(nacre_stats), sizeof(nacre_frame_desc), sizeof(nacre_renderer_desc),
                        sizeof(nacre_error), sizeof(nacre_image_diff)};
    return which >= 0 && which < (int)(sizeof c / sizeof c[0]) ? c[which] : 0;
}
