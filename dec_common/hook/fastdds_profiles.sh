# generated-equivalent of fastdds_profiles.dsv for shells that source the package's .sh hooks
if [ -z "${FASTRTPS_DEFAULT_PROFILES_FILE:-}" ]; then
  export FASTRTPS_DEFAULT_PROFILES_FILE="$COLCON_CURRENT_PREFIX/share/dec_common/config/fastdds_profiles.xml"
fi
