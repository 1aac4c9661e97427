# Embedding (docs/embedding.md): a context on the application's own Vulkan objects, made by the
# example application's setup code (tools/example/app_vulkan.c), rendering as usual.
if(TARGET nacre_example_vk)
  nacre_add_test(NAME test_embed_context SOURCES test_embed_context.c)
  target_link_libraries(test_embed_context PRIVATE nacre_test_render nacre_example_vk)
endif()
