# msgs: LCM types (lcm-gen to build/gen) and the CAN protocol codec.
#
# What other modules use:
#   #include "lcmtypes/ur5e_msgs_joint_state_t.h"   C types    (link $(LIB_LCMTYPES) + lcm)
#   #include "ur5e_msgs/joint_state_t.hpp"          C++ types  (header only; link lcm)
#   #include "can/ur5e_can.h"                       CAN codec  (link $(LIB_CANPROTO))
#   #include "can/can_link.h"                       --can SPEC socket + frame read (same lib)
#   $(call objs,SRCS): | $(LCM_GEN_STAMP)           order your objects after lcm-gen
#   $(LCM_JAR)                                      build/java/ur5e_msgs.jar for lcm-spy
# -Imsgs (codec) and -I$(GEN)/cpp (C++ LCM types) are added to every compile.

CPPFLAGS_BASE += -Imsgs -I$(GEN)/cpp

MSGS_LCM       := $(sort $(wildcard msgs/*.lcm))
MSGS_LCM_NAMES := $(notdir $(MSGS_LCM:.lcm=))
LCM_GEN_C_DIR   := $(GEN)/lcmtypes
LCM_GEN_CPP_DIR := $(GEN)/cpp/ur5e_msgs
LCM_GEN_JAVA_DIR:= $(GEN)/java
LCM_GEN_STAMP   := $(GEN)/.lcm_gen.stamp
LCM_GEN_C_SRCS  := $(patsubst %,$(LCM_GEN_C_DIR)/ur5e_msgs_%.c,$(MSGS_LCM_NAMES))
LCM_GEN_C_HDRS  := $(LCM_GEN_C_SRCS:.c=.h)
LCM_GEN_CPP_HDRS:= $(patsubst %,$(LCM_GEN_CPP_DIR)/%.hpp,$(MSGS_LCM_NAMES))
LIB_LCMTYPES    := $(LIBDIR)/liblcmtypes.a
LCM_JAVA_CLASSES:= $(BUILD)/java/classes
LCM_JAR         := $(BUILD)/java/ur5e_msgs.jar
LCM_SYSTEM_JAR  := /usr/share/java/lcm.jar

# lcm-gen writes into a scratch directory that replaces the old output only
# when every language succeeded, so a failed run leaves nothing half-written.
$(LCM_GEN_STAMP): $(MSGS_LCM)
	@rm -rf $(GEN)/.lcm_tmp && mkdir -p $(GEN)/.lcm_tmp/c $(GEN)/.lcm_tmp/cpp $(GEN)/.lcm_tmp/java
	lcm-gen -c --c-cpath $(GEN)/.lcm_tmp/c --c-hpath $(GEN)/.lcm_tmp/c --cinclude lcmtypes \
	        -x --cpp-hpath $(GEN)/.lcm_tmp/cpp \
	        -j --jpath $(GEN)/.lcm_tmp/java $(MSGS_LCM)
	@rm -rf $(LCM_GEN_C_DIR) $(LCM_GEN_CPP_DIR) $(LCM_GEN_JAVA_DIR) && mkdir -p $(GEN)/cpp
	@mv $(GEN)/.lcm_tmp/c $(LCM_GEN_C_DIR) && mv $(GEN)/.lcm_tmp/cpp/ur5e_msgs $(LCM_GEN_CPP_DIR) \
	  && mv $(GEN)/.lcm_tmp/java $(LCM_GEN_JAVA_DIR) && rm -rf $(GEN)/.lcm_tmp
	@touch $@

$(LCM_GEN_C_SRCS) $(LCM_GEN_C_HDRS) $(LCM_GEN_CPP_HDRS): $(LCM_GEN_STAMP) ;

LCMTYPES_OBJS := $(call objs,$(LCM_GEN_C_SRCS))
# lcm-gen's C leaves a parameter unused in the array-cleanup helpers.
$(LCMTYPES_OBJS): EXTRA_CFLAGS := $(call pc_cflags,lcm) -Wno-unused-parameter
$(LCMTYPES_OBJS): | $(LCM_GEN_STAMP)

$(LIB_LCMTYPES): $(LCMTYPES_OBJS)
	@mkdir -p $(dir $@)
	@rm -f $@
	$(AR) rcs $@ $^

# Java classes for lcm-spy: compiled against Debian's lcm.jar, packed into one jar.
$(LCM_JAR): $(LCM_GEN_STAMP)
	@rm -rf $(LCM_JAVA_CLASSES) && mkdir -p $(LCM_JAVA_CLASSES)
	javac -nowarn -encoding UTF-8 -cp $(LCM_SYSTEM_JAR) -d $(LCM_JAVA_CLASSES) $(LCM_GEN_JAVA_DIR)/ur5e_msgs/*.java
	jar cf $@.tmp -C $(LCM_JAVA_CLASSES) .
	@mv $@.tmp $@

# CAN protocol codec and the CAN link (a --can SPEC opened, one frame read;
# msgs/can/can_link.h), C11, no allocation, used by the executive, the sim and
# tools/canfault.
CANPROTO_SRCS := msgs/can/ur5e_can.c msgs/can/can_link.c
LIB_CANPROTO  := $(LIBDIR)/libcanproto.a

$(LIB_CANPROTO): $(call objs,$(CANPROTO_SRCS))
	@mkdir -p $(dir $@)
	@rm -f $@
	$(AR) rcs $@ $^

.PHONY: msgs
msgs: $(LIB_LCMTYPES) $(LIB_CANPROTO) $(LCM_JAR)
all: msgs
