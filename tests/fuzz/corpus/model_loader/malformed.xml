<strider_model format_version="1"
  <world