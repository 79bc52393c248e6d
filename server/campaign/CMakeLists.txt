# Campaigns: the decision of what follows a finished round (and the morph
# simulation it needs), apart from the store and the network.
add_library(strider_campaign campaign_plan.cpp)
target_link_libraries(strider_campaign PUBLIC strider_opt strider_store strider_core
                      PRIVATE strider_sim strider_model strider_genome)
