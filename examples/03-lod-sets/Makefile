# Level-of-detail sets for every model in MODELS (a file or a folder of
# .obj/.glb): groups, the lod-chain levels, manifest and contact sheet
# (lod.lod.png), then `make table`.
#   make                         the bundled Ingolstadt building
#   make -j4 MODELS=../../../shared/data/meshes/ingolstadt-lod3
#   make MODELS=path/to/model.obj UP=y           force the up axis (default auto: gestalt-group decides)
# One folder per model and pattern rules keep -j safe; a second make does nothing.
BIN    ?= ../../build/tools
MODELS ?= ../data/ingolstadt-4018257
OUT    ?= out
UP     ?= auto
LEVELS ?= 4
export GF_CONFIG_DIR ?= $(abspath ../../configs)

files  := $(if $(wildcard $(MODELS)/.),$(wildcard $(MODELS)/*.obj $(MODELS)/*.glb),$(MODELS))
stems  := $(sort $(basename $(notdir $(files))))
lods   := $(foreach s,$(stems),$(OUT)/$(s)/lod.json)
vpath %.obj $(sort $(dir $(files)))
vpath %.glb $(sort $(dir $(files)))

all: $(lods)

$(OUT)/%/groups.json: %.obj
	mkdir -p $(@D)
	$(BIN)/gestalt-group -i $< --up $(UP) -o $@ --preview $(@D)/groups.png

$(OUT)/%/groups.json: %.glb
	mkdir -p $(@D)
	$(BIN)/gestalt-group -i $< -o $@ --preview $(@D)/groups.png

# lod-chain writes lod-0..N.glb and lod.lod.json as one set; lod.json is the manifest's stable name.
$(OUT)/%/lod.json: $(OUT)/%/groups.json
	$(BIN)/lod-chain -i $(firstword $(filter %/$*.obj %/$*.glb $*.obj $*.glb,$(files))) -g $< -o $(@D)/lod --levels $(LEVELS) --preview
	mv $(@D)/lod.lod.json $@

table: $(lods)
	@$(BIN)/lod-chain summary $(lods)

clean:
	rm -rf $(OUT)

.SECONDARY:  # keep the groups files
.PHONY: all table clean
