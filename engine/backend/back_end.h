// The back end: uploads a scene's meshes and textures and compiles every program
// variant of the front end's load-time list, then executes the plans it is given.
// It only binds and draws: what to draw, with which variant, matrix, color and
// stencil mode, is the plan's. Its GL state goes through one StateCache.
#pragma once

#include "base/diagnostics.h"
#include "frontend/frontend.h"
#include "frontend/plan.h"
#include "frontend/program_set.h"
#include "gl/gl.h"
#include "gl/state.h"
#include "scene/scene.h"

#include <map>
#include <memory>
#include <vector>

namespace lanterne {

// The framebuffer a frame is drawn into, with its viewport and its format.
struct Target {
    GLuint framebuffer = 0;
    Scissor viewport;
    TargetFormat format;
    // The bound draw framebuffer and viewport, as the caller left them.
    static Target bound();
};

// Whether this GL can lay reversed depth: clip control and a float depth buffer.
bool has_reversed_depth();
// `settings` as this GL can honor them: without reversed depth, standard depth for
// every frame.
RenderSettings supported_settings(const RenderSettings& settings);

class BackEnd {
  public:
    // Uploads the scene, makes the swatches `materials` bind and compiles every
    // variant of `programs` (the front end's, FrontEnd::programs and materials). A
    // custom program that does not compile is reported to `diag` with its file, line
    // and column; then the result is null. `scene` must outlive the back end.
    static std::unique_ptr<BackEnd> create(const Scene& scene, const RenderSettings& settings,
                                           const ProgramSet& programs,
                                           const std::vector<MaterialParams>& materials,
                                           Diagnostics& diag);
    BackEnd(const BackEnd&) = delete;
    BackEnd& operator=(const BackEnd&) = delete;

    // Draws the plan into `target`. Throws std::logic_error for a plan that names a
    // program variant the load-time list lacks: a frame never compiles.
    FrameStats execute(const FramePlan& plan, const Target& target);
    // The variants listed (ProgramVariant::reported), with the driver's native
    // instruction count.
    std::vector<ProgramReport> programs() const;
    // What the back end believes the GL state is (tests compare it with the GL's).
    const gl::StateCache& state() const { return state_; }
    // The multisampled target the last frame drew into (RenderSettings::antialias
    // above 1), made at the first frame of its format and again when the size
    // changes; empty (no GL object at all) when the frames do not multisample.
    const gl::MultisampleTarget& multisample_target() const {
        return multisample_[multisample_used_];
    }
    // How many multisampled targets exist (0 while no frame multisamples).
    int multisample_targets() const { return bool(multisample_[0]) + bool(multisample_[1]); }

  private:
    BackEnd() = default;
    struct GpuMesh {
        gl::Buffer vertices, indices;
        gl::Buffer colors; // only for a mesh with vertex colours (texcoord_color)
    };
    struct CompiledProgram {
        ProgramVariant variant;
        gl::ArbProgram program;
    };
    // What a surface's draw binds: its object, material and programs.
    struct DrawBinding {
        int object = 0;
        int material = -1; // none: the fixed state of the programs bound
        TextureBinding textures = TextureBinding::MaterialTextures;
        bool minified = true;
        bool mirrored = false;
        bool toward_eye = false;
        ProgramId vertex_program = no_program, fragment_program = no_program;
        bool material_params = false; // the engine's fragment programs read them
    };

    // Load.
    void upload_meshes(Diagnostics& diag);
    void upload_textures(Diagnostics& diag);
    void make_attenuation_texture(Diagnostics& diag);
    void make_swatches(const std::vector<MaterialParams>& materials);
    void make_swatch(glm::vec3 color);
    bool compile_programs(const ProgramSet& programs, Diagnostics& diag);
    bool needs_attenuation_texture() const;

    // Stages of execute.
    void check_plan(const FramePlan& plan) const;
    void begin_frame(const FramePlan& plan, const Target& target);
    FrameStats draw_passes(const FramePlan& plan);
    void ambient_pass(const FramePlan& plan, FrameStats& stats);
    void light_pass(const FramePlan& plan, std::size_t index, FrameStats& stats);
    gl::DrawState stencil_setup(const FramePlan& plan, const LightPass& pass, std::size_t index,
                                LightStats& stats);
    void shadow_volumes(const FramePlan& plan, const LightPass& pass, const gl::DrawState& base,
                        LightStats& stats);
    void draw_volumes(const FramePlan& plan, const LightPass& pass, const gl::DrawState& state,
                      bool update_stencil);
    void fold_shadow_count(const FramePlan& plan, const LightPass& pass,
                           const gl::DrawState& volumes);
    void light_volume(const LightPass& pass, const gl::DrawState& light);
    void interactions(const FramePlan& plan, const LightPass& pass, const gl::DrawState& state,
                      FrameStats& stats);
    void count_useful_fragments(const FramePlan& plan, FrameStats& stats);
    void draw_useful(const FramePlan& plan, const LightPass& pass, const gl::Query& query,
                     const gl::DrawState& state);
    void resolve_samples(const FramePlan& plan, const Target& target);
    void resolve(const FramePlan& plan, const Target& target);
    void debug_overlay(const FramePlan& plan);
    void end_frame();

    // Binding.
    void bind_draw(const FramePlan& plan, const DrawBinding& draw, const gl::DrawState& state);
    void bind_object(const FramePlan& plan, int object);
    void bind_light(const LightPass& pass);
    void bind_mesh(int mesh);
    void bind_material_textures(const MaterialParams& material, TextureBinding policy);
    void set_min_filters(const MaterialParams& material, bool minified);
    GLuint program(ProgramId id) const { return programs_[std::size_t(id)].program.id(); }
    GLuint swatch(glm::vec3 color) const;
    std::uint64_t submit(const std::vector<IndexRange>& ranges);

    const Scene* scene_ = nullptr;
    RenderSettings settings_;
    gl::StateCache state_;
    gl::RenderTarget accumulation_; // Accumulation::Float
    gl::RenderTarget depth_copy_;   // reversed depth, Direct: the target's copy
    // FramePlan::samples above 1: one of 8-bit formats, one of floats (an 8-bit
    // capture with its float twin for NaN counts alternates; none is remade).
    gl::MultisampleTarget multisample_[2];
    int multisample_used_ = 0;
    std::vector<GpuMesh> meshes_;
    std::vector<gl::Texture> textures_;             // parallel to scene_->textures
    std::vector<GLint> min_filters_;                // each texture's, as last set
    std::map<std::uint32_t, gl::Texture> swatches_; // 1x1 textures, by 8-bit color
    gl::Texture attenuation_;
    std::vector<CompiledProgram> programs_; // parallel to ProgramSet::variants
    // Fragment counting: one query per light for the shaded fragments, one for the useful.
    std::vector<gl::Query> shaded_queries_, useful_queries_;
    gl::Query stencil_query_;        // shadow volumes' fragments
    gl::Buffer shadow_buffer_;       // the frame's shadow volumes, streamed once a frame
    gl::Buffer light_volume_buffer_; // light_volume_triangles()
    gl::Buffer marker_buffer_;       // the debug overlay's lines and points
    std::vector<GLsizei> counts_;    // submit's, kept between draws
    std::vector<const void*> offsets_;
};

} // namespace lanterne
