# The kernel-CAN test (label kernel-can): the puck emulator and the hw backend over vcan0, directly
# where this kernel has vcan, else inside Debian's kernel booted under qemu (tcg). The script skips
# (exit 77) with a loud reason only when neither is possible. Kernel and modules are cached in
# BUILD/qemu-cache (downloaded once with apt-get download).
if(TARGET test_emu AND TARGET fingerbench)
  add_test(NAME kernel_can_qemu
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/qemu-can/run.sh
                   --test-emu $<TARGET_FILE:test_emu>
                   --fingerbench $<TARGET_FILE:fingerbench>
                   --cache ${PROJECT_BINARY_DIR}/qemu-cache
                   --timeout 600)
  set_tests_properties(kernel_can_qemu PROPERTIES LABELS kernel-can SKIP_RETURN_CODE 77
                       TIMEOUT 660)
endif()
