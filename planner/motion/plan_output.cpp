#include "plan_output.hpp"

namespace plan {

wpf::Plan make_plan(const scene::Scene &sc, const AssemblyTask &task, const Arm &arm, const std::vector<Step> &steps,
                    const std::vector<std::string> &header_comments) {
    wpf::Plan pl;
    pl.robot = sc.robot_model;
    pl.scene = sc.name;
    pl.tcp = arm.T_flange_tcp();
    for (int j = 0; j < UR5E_DOF; ++j) pl.home[j] = sc.home[j];
    pl.header_comments = header_comments;
    for (const PieceTask &pt : task.pieces)
        for (int k = 0; k < (int)pt.poses.size(); ++k) {
            wpf::PartPose pp;
            pp.piece = pt.piece;
            pp.k = k;
            pp.pose = arm.to_base(pt.poses[k]);
            pl.parts.push_back(pp);
        }
    for (const Step &st : steps) {
        wpf::Segment sg;
        switch (st.kind) {
        case Step::Joint:
            sg.kind = wpf::Segment::Joint;
            for (const Q &q : st.q) sg.q.push_back(q);
            break;
        case Step::Line:
            sg.kind = wpf::Segment::Line;
            sg.q.push_back(st.q.back());
            sg.speed_m_s = st.speed_m_s;
            sg.contact = st.contact;
            sg.to = arm.to_base(st.to);
            break;
        case Step::Grip:
            sg.kind = wpf::Segment::Grip;
            sg.width_m = st.width_m;
            sg.rotation_rad = st.rotation_rad;
            break;
        case Step::Pick:
        case Step::Place:
            sg.kind = st.kind == Step::Pick ? wpf::Segment::Pick : wpf::Segment::Place;
            sg.piece = st.piece;
            sg.k = st.k;
            break;
        }
        pl.segments.push_back(sg);
    }
    return pl;
}

}  // namespace plan
